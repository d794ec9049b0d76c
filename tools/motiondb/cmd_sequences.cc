// motiondb ls | show | export | rm: commands on stored sequences.
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "motiondb/gltf.h"
#include "motiondb/import.h"
#include "tools/motiondb/cli.h"

namespace motiondb::cli {

namespace {

// Tags as k=v words, each Printable.
std::string TagText(const SequenceInfo& info) {
  std::string out;
  for (const auto& [k, v] : info.tags) out += (out.empty() ? "" : " ") + Printable(k) + "=" + Printable(v);
  return out;
}

}  // namespace

void AddList(CLI::App& app, Outcome& out) {
  auto* cmd = app.add_subcommand("ls", "List the stored sequences");
  auto db_path = std::make_shared<std::string>();
  auto as_json = std::make_shared<bool>(false);
  auto where = std::make_shared<std::vector<std::string>>();
  cmd->add_option("DB", *db_path, "Database directory")->required();
  cmd->add_flag("--json", *as_json, "Print a JSON array");
  cmd->add_option("--where", *where, "Only sequences tagged KEY=VALUE (repeatable; all must hold)");
  cmd->callback([&out, db_path, as_json, where] {
    Tags filter;
    Status s = ParseWhere(*where, &filter);
    if (!s.ok()) return void(out.exit_code = (Report("ls", s), kExitUsage));
    std::unique_ptr<Database> db;
    std::vector<SequenceInfo> list;
    s = OpenDatabase(*db_path, true, &db);
    if (s.ok()) s = db->List(&list);
    if (!s.ok()) return void(out.exit_code = Report("ls", s));
    std::erase_if(list, [&](const SequenceInfo& i) { return !TagsMatch(i.tags, filter); });
    if (*as_json) {
      nlohmann::json arr = nlohmann::json::array();
      for (const auto& i : list) arr.push_back(SequenceJson(i));
      PrintJson(arr);
      return;
    }
    std::printf("%6s  %-48s %8s %7s %8s  %s\n", "id", "name", "frames", "fps", "skeleton", "tags");
    for (const auto& i : list)
      std::printf("%6llu  %-48s %8u %7.2f %8llu  %s\n", (unsigned long long)i.id, Printable(i.name).c_str(),
                  i.frame_count, i.fps(), (unsigned long long)i.skeleton_id, TagText(i).c_str());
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
                (unsigned long long)info.id, Printable(info.name).c_str(), info.frame_count,
                info.frame_count * info.frame_time, info.fps());
    std::printf("skeleton    %llu: %u joints, %u channels\n", (unsigned long long)info.skeleton_id,
                info.joint_count, info.channel_count);
    std::printf("format      %s\nsource      %s\nstored      %llu bytes\ntags        %s\n",
                std::string(SourceFormatName(info.source)).c_str(), Printable(info.source_path).c_str(),
                (unsigned long long)info.stored_bytes, TagText(info).c_str());
  });
}

namespace {

struct ExportArgs {
  std::string db, seq, frames, output, format;
  double scale = 0;
};

// The format asked for, else the output's extension, else BVH.
std::string ExportFormat(const ExportArgs& a) {
  if (!a.format.empty()) return a.format;
  std::string ext = std::filesystem::path(a.output).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".glb" ? "glb" : ext == ".gltf" ? "gltf" : "bvh";
}

Status WriteOutput(const std::string& path, const std::string& bytes) {
  if (path.empty()) {
    std::cout << bytes;
    std::cout.flush();
    return std::cout ? Status::OK() : Status::IOError("cannot write to stdout");
  }
  std::ofstream file(path, std::ios::binary);
  file << bytes;
  file.close();
  return file ? Status::OK() : Status::IOError(path + ": cannot write");
}

int RunExport(const ExportArgs& a) {
  uint32_t begin = 0, end = 0;
  const std::string format = ExportFormat(a);
  std::unique_ptr<Database> db;
  SequenceInfo info;
  Motion motion;
  Status s = OpenDatabase(a.db, true, &db);
  if (s.ok()) s = db->Find(a.seq, &info);
  if (s.ok()) {
    // Checked against the sequence's own length: a usage error.
    Status range = FrameRange(a.frames, info.frame_count, "sequence '" + info.name + "'", &begin, &end);
    if (!range.ok()) return Report("export", range), kExitUsage;
  }
  if (s.ok()) s = db->ReadMotion(info.id, begin, end, &motion);
  if (!s.ok()) return Report("export", s);
  std::string bytes;
  if (format == "bvh") {
    bytes = io::WriteBvh(motion, 0, motion.frame_count);
  } else {
    io::GltfWriteOptions options;
    options.binary = format == "glb";
    options.scale = a.scale;
    options.animation_name = info.name;
    s = io::WriteGltf(motion, 0, motion.frame_count, options, &bytes);
    if (!s.ok()) return Report("export", s.WithContext(info.name));
  }
  return Report("export", WriteOutput(a.output, bytes));
}

}  // namespace

void AddExport(CLI::App& app, Outcome& out) {
  auto* cmd = app.add_subcommand("export", "Write a stored sequence (or frames of it) as BVH or glTF");
  auto args = std::make_shared<ExportArgs>();
  cmd->add_option("DB", args->db, "Database directory")->required();
  cmd->add_option("SEQ", args->seq, "Sequence id or name")->required();
  cmd->add_option("--frames", args->frames, "Frames A:B, [A, B), A < B <= the sequence's frames (default: all)");
  cmd->add_option("-o,--output", args->output, "Output file (default: stdout)");
  cmd->add_option("--format", args->format,
                  "bvh, glb (binary glTF) or gltf (JSON glTF); default: from the output's extension, else bvh")
      ->check(CLI::IsMember({"bvh", "glb", "gltf"}));
  cmd->add_option("--scale", args->scale,
                  "glTF only: multiply lengths by this (default: glTF captures 1, others the power of ten "
                  "that makes the first frame 0.3-3 m tall)")
      ->check(RealIn(0, 1000, /*open_lo=*/true));
  cmd->callback([&out, args] { out.exit_code = RunExport(*args); });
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
