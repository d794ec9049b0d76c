// motiondb ls | show | export | rm: commands on stored sequences.
#include <cstdio>
#include <fstream>
#include <iostream>

#include "motiondb/import.h"
#include "tools/motiondb/cli.h"

namespace motiondb::cli {

namespace {

std::string TagText(const SequenceInfo& info) {
  std::string out;
  for (const auto& [k, v] : info.tags) out += (out.empty() ? "" : " ") + k + "=" + v;
  return out;
}

}  // namespace

void AddList(CLI::App& app, Outcome& out) {
  auto* cmd = app.add_subcommand("ls", "List the stored sequences");
  auto db_path = std::make_shared<std::string>();
  auto as_json = std::make_shared<bool>(false);
  cmd->add_option("DB", *db_path, "Database directory")->required();
  cmd->add_flag("--json", *as_json, "Print a JSON array");
  cmd->callback([&out, db_path, as_json] {
    std::unique_ptr<Database> db;
    std::vector<SequenceInfo> list;
    Status s = OpenDatabase(*db_path, true, &db);
    if (s.ok()) s = db->List(&list);
    if (!s.ok()) return void(out.exit_code = Report("ls", s));
    if (*as_json) {
      nlohmann::json arr = nlohmann::json::array();
      for (const auto& i : list) arr.push_back(SequenceJson(i));
      PrintJson(arr);
      return;
    }
    std::printf("%6s  %-48s %8s %7s %8s  %s\n", "id", "name", "frames", "fps", "skeleton", "tags");
    for (const auto& i : list)
      std::printf("%6llu  %-48s %8u %7.2f %8llu  %s\n", (unsigned long long)i.id, i.name.c_str(), i.frame_count,
                  i.fps(), (unsigned long long)i.skeleton_id, TagText(i).c_str());
  });
}

void AddShow(CLI::App& app, Outcome& out) {
  auto* cmd = app.add_subcommand("show", "Show one sequence (by id or name)");
  auto db_path = std::make_shared<std::string>();
  auto seq = std::make_shared<std::string>();
  auto as_json = std::make_shared<bool>(false);
  cmd->add_option("DB", *db_path, "Database directory")->required();
  cmd->add_option("SEQ", *seq, "Sequence id or name")->required();
  cmd->add_flag("--json", *as_json, "Print JSON");
  cmd->callback([&out, db_path, seq, as_json] {
    std::unique_ptr<Database> db;
    SequenceInfo info;
    Motion motion;
    Status s = OpenDatabase(*db_path, true, &db);
    if (s.ok()) s = db->Find(*seq, &info);
    if (s.ok()) s = db->ReadMotion(info.id, 0, 0, &motion);  // the skeleton, no frames
    if (!s.ok()) return void(out.exit_code = Report("show", s));
    nlohmann::json j = SequenceJson(info);
    nlohmann::json joints = nlohmann::json::array();
    for (const Joint& jt : motion.skeleton.joints) joints.push_back(jt.name);
    j["joint_names"] = joints;
    if (*as_json) return PrintJson(j);
    std::printf("id          %llu\nname        %s\nframes      %u (%.3f s at %.3f fps)\n",
                (unsigned long long)info.id, info.name.c_str(), info.frame_count,
                info.frame_count * info.frame_time, info.fps());
    std::printf("skeleton    %llu: %u joints, %u channels\n", (unsigned long long)info.skeleton_id,
                info.joint_count, info.channel_count);
    std::printf("format      %s\nsource      %s\nstored      %llu bytes\ntags        %s\n",
                info.source == SourceFormat::kBvh ? "bvh" : "asf/amc", info.source_path.c_str(),
                (unsigned long long)info.stored_bytes, TagText(info).c_str());
  });
}

void AddExport(CLI::App& app, Outcome& out) {
  auto* cmd = app.add_subcommand("export", "Write a stored sequence as BVH");
  auto db_path = std::make_shared<std::string>();
  auto seq = std::make_shared<std::string>();
  auto frames = std::make_shared<std::string>();
  auto output = std::make_shared<std::string>();
  cmd->add_option("DB", *db_path, "Database directory")->required();
  cmd->add_option("SEQ", *seq, "Sequence id or name")->required();
  cmd->add_option("--frames", *frames, "Frame range A:B, [A, B) (default: all)");
  cmd->add_option("-o,--output", *output, "Output file (default: stdout)");
  cmd->callback([&out, db_path, seq, frames, output] {
    uint32_t begin = 0, end = UINT32_MAX;
    if (!frames->empty()) {
      Status s = ParseFrameRange(*frames, &begin, &end);
      if (!s.ok()) return void(out.exit_code = (Report("export", s), kExitUsage));
    }
    std::unique_ptr<Database> db;
    SequenceInfo info;
    Motion motion;
    Status s = OpenDatabase(*db_path, true, &db);
    if (s.ok()) s = db->Find(*seq, &info);
    if (s.ok()) s = db->ReadMotion(info.id, begin, end, &motion);
    if (!s.ok()) return void(out.exit_code = Report("export", s));
    const std::string text = io::WriteBvh(motion, 0, motion.frame_count);
    if (output->empty()) {
      std::cout << text;
      std::cout.flush();
      out.exit_code = std::cout ? kExitOk : Report("export", Status::IOError("cannot write to stdout"));
      return;
    }
    std::ofstream file(*output, std::ios::binary);
    file << text;
    file.close();
    if (!file) out.exit_code = Report("export", Status::IOError(*output + ": cannot write"));
  });
}

void AddRemove(CLI::App& app, Outcome& out) {
  auto* cmd = app.add_subcommand("rm", "Remove a sequence (by id or name)");
  auto db_path = std::make_shared<std::string>();
  auto seq = std::make_shared<std::string>();
  cmd->add_option("DB", *db_path, "Database directory")->required();
  cmd->add_option("SEQ", *seq, "Sequence id or name")->required();
  cmd->callback([&out, db_path, seq] {
    std::unique_ptr<Database> db;
    Status s = OpenDatabase(*db_path, false, &db);
    if (s.ok()) s = db->Remove(*seq);
    out.exit_code = Report("rm", s);
  });
}

}  // namespace motiondb::cli
