// motiondb init | stat | dump | verify: whole-database commands.
#include <cstdio>
#include <iomanip>
#include <iostream>

#include "motiondb/maintenance.h"
#include "tools/motiondb/cli.h"

namespace motiondb::cli {

void AddInit(CLI::App& app, Outcome& out) {
  auto* cmd = app.add_subcommand("init", "Create an empty database in directory DB");
  auto db_path = std::make_shared<std::string>();
  cmd->add_option("DB", *db_path, "Database directory (created)")->required();
  cmd->callback([&out, db_path] {
    OpenOptions options;
    options.create_if_missing = true;
    options.error_if_exists = true;
    std::unique_ptr<Database> db;
    out.exit_code = Report("init", Database::Open(*db_path, options, &db));
  });
}

void AddStat(CLI::App& app, Outcome& out) {
  auto* cmd = app.add_subcommand("stat", "Counts and bytes per sub-database, compression ratio");
  auto db_path = std::make_shared<std::string>();
  auto as_json = std::make_shared<bool>(false);
  cmd->add_option("DB", *db_path, "Database directory")->required();
  cmd->add_flag("--json", *as_json, "Print JSON");
  cmd->callback([&out, db_path, as_json] {
    std::unique_ptr<Database> db;
    DatabaseStats st;
    Status s = OpenDatabase(*db_path, true, &db);
    if (s.ok()) s = db->Stat(&st);
    if (!s.ok()) return void(out.exit_code = Report("stat", s));
    const double ratio = st.stored_frame_bytes ? double(st.raw_frame_bytes) / st.stored_frame_bytes : 0.0;
    if (*as_json) {
      nlohmann::json tables = nlohmann::json::object();
      for (const auto& t : st.tables) tables[t.name] = {{"entries", t.entries}, {"bytes", t.bytes}};
      PrintJson(nlohmann::json{{"format_version", st.format_version}, {"sequences", st.sequences},
                               {"skeletons", st.skeletons}, {"frames", st.frames},
                               {"raw_frame_bytes", st.raw_frame_bytes},
                               {"stored_frame_bytes", st.stored_frame_bytes},
                               {"compression_ratio", ratio}, {"file_bytes", st.file_bytes},
                               {"map_bytes", st.map_bytes}, {"tables", tables}});
      return;
    }
    std::printf("database     %s (format %u)\n", Printable(*db_path).c_str(), st.format_version);
    std::printf("sequences    %llu\nskeletons    %llu\nframes       %llu\n", (unsigned long long)st.sequences,
                (unsigned long long)st.skeletons, (unsigned long long)st.frames);
    std::printf("frame data   %.2f MB as float32, %.2f MB stored (%.1fx)\n", st.raw_frame_bytes / 1e6,
                st.stored_frame_bytes / 1e6, ratio);
    std::printf("file         %.2f MB (map %.0f MB)\n\n", st.file_bytes / 1e6, st.map_bytes / 1e6);
    std::printf("%-16s %12s %14s\n", "table", "entries", "bytes");
    for (const auto& t : st.tables)
      std::printf("%-16s %12llu %14llu\n", t.name.c_str(), (unsigned long long)t.entries,
                  (unsigned long long)t.bytes);
  });
}

void AddDump(CLI::App& app, Outcome& out) {
  auto* cmd = app.add_subcommand("dump", "Every record as JSON lines");
  auto db_path = std::make_shared<std::string>();
  cmd->add_option("DB", *db_path, "Database directory")->required();
  cmd->callback([&out, db_path] {
    std::unique_ptr<Database> db;
    Status s = OpenDatabase(*db_path, true, &db);
    if (s.ok()) s = db->Dump([](const std::string& line) { std::cout << line << '\n'; });
    std::cout.flush();
    out.exit_code = Report("dump", s);
  });
}

void AddVerify(CLI::App& app, Outcome& out) {
  auto* cmd = app.add_subcommand("verify", "Check every record, checksum and reference");
  auto db_path = std::make_shared<std::string>();
  cmd->add_option("DB", *db_path, "Database directory")->required();
  cmd->callback([&out, db_path] {
    VerifyReport report;
    Status s = VerifyDatabase(*db_path, &report);  // also when the database is too damaged to open
    if (!s.ok()) return void(out.exit_code = Report("verify", s));
    for (const auto& p : report.problems) std::cerr << "motiondb verify: " << Printable(p) << "\n";
    std::cout << (report.ok() ? "ok" : "FAILED") << ": " << report.records << " records and " << report.pages
              << " pages checked, " << report.problems.size() << " problems\n";
    out.exit_code = report.ok() ? kExitOk : kExitFailed;
  });
}

}  // namespace motiondb::cli
