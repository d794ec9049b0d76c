// motiondb skeleton FILE [--map MAP]: how a capture's skeleton maps onto the body.
#include <iostream>

#include "motiondb/body.h"
#include "motiondb/import.h"
#include "tools/motiondb/cli.h"

namespace motiondb::cli {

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
    io::ImportWarnings warnings;
    options.warnings = &warnings;
    Motion motion;
    Status s = io::ImportFile(*file, options, &motion);  // its errors name the file
    for (const std::string& w : warnings) Warn("skeleton", w);
    std::string mapping;
    if (s.ok() && !map_file->empty()) s = ReadTextFile(*map_file, &mapping);
    std::string description;
    // Mapped as ingest maps it: the capture's own poses decide what the names leave open.
    if (s.ok()) s = body::DescribeBodyMapping(motion, mapping, *map_file, &description).WithContext(*file);
    if (!s.ok()) return void(out.exit_code = Report("skeleton", s));
    std::cout << description;
  });
}

}  // namespace motiondb::cli
