// motiondb backup | recover | load: whole databases, damaged ones included.
#include <cstdio>
#include <fstream>
#include <iostream>

#include "motiondb/maintenance.h"
#include "tools/motiondb/cli.h"

namespace motiondb::cli {

void AddBackup(CLI::App& app, Outcome& out) {
  auto* cmd = app.add_subcommand("backup", "Write a consistent, compacted copy of DB into OUT (writers may go on); "
                                           "never cp a database that is in use");
  auto db_path = std::make_shared<std::string>();
  auto to = std::make_shared<std::string>();
  cmd->add_option("DB", *db_path, "Database directory")->required();
  cmd->add_option("OUT", *to, "New database directory (created)")->required();
  cmd->callback([&out, db_path, to] {
    std::unique_ptr<Database> db;
    Status s = OpenDatabase(*db_path, true, &db);
    if (s.ok()) s = db->Backup(*to);
    if (!s.ok()) return void(out.exit_code = Report("backup", s));
    std::printf("backed up %s to %s\n", Printable(*db_path).c_str(), Printable(*to).c_str());
  });
}

void AddRecover(CLI::App& app, Outcome& out) {
  auto* cmd = app.add_subcommand("recover", "Copy every intact capture (with its tags) of a damaged DB into a new "
                                            "database OUT, and list what could not be copied");
  auto db_path = std::make_shared<std::string>();
  auto to = std::make_shared<std::string>();
  cmd->add_option("DB", *db_path, "Database directory (read only, never written)")->required();
  cmd->add_option("OUT", *to, "New database directory (created)")->required();
  cmd->callback([&out, db_path, to] {
    RecoverReport r;
    Status s = RecoverDatabase(*db_path, *to, &r);
    if (!s.ok()) return void(out.exit_code = Report("recover", s));
    for (const auto& d : r.damage) std::cerr << "motiondb recover: damaged: " << Printable(d) << "\n";
    for (const auto& l : r.lost) std::cerr << "motiondb recover: lost: " << Printable(l) << "\n";
    std::printf("recovered %llu captures (%llu skeletons) into %s; %zu could not be copied\n",
                (unsigned long long)r.sequences, (unsigned long long)r.skeletons, Printable(*to).c_str(), r.lost.size());
    if (r.had_index) std::printf("the index was not copied: run `motiondb index build %s`\n", Printable(*to).c_str());
    out.exit_code = r.lost.empty() ? kExitOk : kExitFailed;
  });
}

void AddLoad(CLI::App& app, Outcome& out) {
  auto* cmd = app.add_subcommand("load", "Create database OUT from the output of `motiondb dump`");
  auto to = std::make_shared<std::string>();
  auto input = std::make_shared<std::string>("-");
  cmd->add_option("OUT", *to, "New database directory (created)")->required();
  cmd->add_option("DUMP", *input, "Dump file (default: standard input)");
  cmd->callback([&out, to, input] {
    std::ifstream file;
    if (*input != "-") {
      file.open(*input, std::ios::binary);
      if (!file) return void(out.exit_code = Report("load", Status::IOError(*input + ": cannot open")));
    }
    std::istream& in = *input == "-" ? std::cin : file;
    LoadReport r;
    Status s = LoadDatabase(*to, [&](std::string* line) { return static_cast<bool>(std::getline(in, *line)); }, &r);
    if (s.ok() && in.bad()) s = Status::IOError(*input + ": read error");
    if (!s.ok()) return void(out.exit_code = Report("load", s.WithContext(*input == "-" ? "stdin" : *input)));
    std::printf("loaded %llu sequences (%llu lines) into %s%s\n", (unsigned long long)r.sequences,
                (unsigned long long)r.records, Printable(*to).c_str(), r.index ? "; the index was rebuilt" : "");
  });
}

}  // namespace motiondb::cli
