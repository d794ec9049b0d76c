// motiondb synth OUTDIR [--count N] [--seed S]: labelled procedural captures.
#include <cstdio>

#include "tools/motiondb/cli.h"
#include "tools/synth/synth.h"

namespace motiondb::cli {

void AddSynth(CLI::App& app, Outcome& out) {
  auto* cmd = app.add_subcommand("synth", "Write labelled synthetic BVH captures and a labels.tsv");
  auto dir = std::make_shared<std::string>();
  auto options = std::make_shared<synth::SynthOptions>();
  cmd->add_option("OUTDIR", *dir, "Output directory (created)")->required();
  cmd->add_option("--count", options->count, "Number of sequences")->capture_default_str();
  cmd->add_option("--seed", options->seed, "Random seed (same seed, same files)")->capture_default_str();
  cmd->add_option("--fps", options->fps, "Frames per second")->capture_default_str();
  cmd->add_option("--chain-fraction", options->chain_fraction, "Share of sequences that chain several classes")
      ->capture_default_str();
  cmd->add_option("--noise", options->noise, "Scale of the smooth perturbations")->capture_default_str();
  cmd->callback([&out, dir, options] {
    Status s = synth::ValidateOptions(*options);
    if (!s.ok()) return void(out.exit_code = (Report("synth", s), kExitUsage));
    ProgressBar bar("synth");
    s = synth::WriteDataset(*dir, *options, [&](uint64_t done, uint64_t total) { bar.Update(done, total); });
    bar.Finish();
    if (!s.ok()) return void(out.exit_code = Report("synth", s));
    std::printf("wrote %u sequences and labels.tsv to %s\n", options->count, dir->c_str());
  });
}

}  // namespace motiondb::cli
