// motiondb skeleton FILE [--map MAP]: how a capture's skeleton maps onto the body.
#include <fstream>
#include <iostream>
#include <sstream>

#include "engine/body/body_map.h"
#include "engine/io/import.h"
#include "tools/motiondb/cli.h"

namespace motiondb::cli {

namespace {

Status ReadMapping(const std::string& path, body::MappingOverride* out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::IOError(path + ": cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  return body::ReadMappingFile(text.str(), path, out);
}

}  // namespace

void AddSkeleton(CLI::App& app, Outcome& out) {
  auto* cmd = app.add_subcommand("skeleton", "Print how a capture's skeleton maps onto the 18-node body tree");
  auto file = std::make_shared<std::string>();
  auto map_file = std::make_shared<std::string>();
  auto asf = std::make_shared<std::string>();
  cmd->add_option("FILE", *file, "A BVH or AMC capture")->required();
  cmd->add_option("--map", *map_file, "Mapping file that overrides the built-in rules");
  cmd->add_option("--asf", *asf, "Skeleton for an .amc file");
  cmd->callback([&out, file, map_file, asf] {
    io::ImportOptions options;
    options.asf_override = *asf;
    Motion motion;
    Status s = io::ImportFile(*file, options, &motion);
    body::MappingOverride mapping;
    if (s.ok() && !map_file->empty()) s = ReadMapping(*map_file, &mapping);
    body::BodyMap map;
    if (s.ok()) s = body::MapSkeleton(motion.skeleton, map_file->empty() ? nullptr : &mapping, &map);
    if (!s.ok()) return void(out.exit_code = Report("skeleton", s.WithContext(*file)));
    std::cout << body::DescribeMapping(motion.skeleton, map);
  });
}

}  // namespace motiondb::cli
