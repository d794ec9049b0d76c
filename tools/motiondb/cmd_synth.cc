// motiondb synth OUTDIR [--count N] [--seed S]: labelled procedural captures.
// motiondb variants SRC OUTDIR [--per-take N]: plausible relatives of real captures.
#include <cstdio>

#include "tools/motiondb/cli.h"
#include "tools/synth/synth.h"
#include "tools/synth/variants.h"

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

void AddVariants(CLI::App& app, Outcome& out) {
  auto* cmd = app.add_subcommand("variants",
                                 "Write variants of real captures (tempo, proportions, placement, noise, trims) "
                                 "and their labels.tsv");
  auto src = std::make_shared<std::string>();
  auto dir = std::make_shared<std::string>();
  auto labels = std::make_shared<std::string>();
  auto o = std::make_shared<synth::VariantOptions>();
  cmd->add_option("SRC", *src, "A capture file or a folder of them (recursively)")->required();
  cmd->add_option("OUTDIR", *dir, "Output directory (created)")->required();
  cmd->add_option("--labels", *labels, "Label table of the sources (file names relative to SRC)");
  cmd->add_option("--per-take", o->per_take, "Variants of each capture")->capture_default_str();
  cmd->add_option("--seed", o->seed, "Random seed (same seed, same files)")->capture_default_str();
  cmd->add_option("--tempo-min", o->tempo_min, "Slowest playback speed factor")->capture_default_str();
  cmd->add_option("--tempo-max", o->tempo_max, "Fastest playback speed factor")->capture_default_str();
  cmd->add_option("--body-scale", o->body_scale, "Whole-body scale range (+-)")->capture_default_str();
  cmd->add_option("--noise", o->noise_degrees, "Smooth joint-angle noise, degrees")->capture_default_str();
  cmd->add_option("--max-trim", o->max_trim, "Largest share of frames cut from the start")->capture_default_str();
  cmd->callback([&out, src, dir, labels, o] {
    Status s = synth::ValidateVariantOptions(*o);
    if (!s.ok()) return void(out.exit_code = (Report("variants", s), kExitUsage));
    ProgressBar bar("variants");
    s = synth::WriteVariants(*src, *labels, *dir, *o, [&](uint64_t done, uint64_t total) { bar.Update(done, total); });
    bar.Finish();
    if (!s.ok()) return void(out.exit_code = Report("variants", s));
    std::printf("wrote %u variants of each capture and labels.tsv to %s\n", o->per_take, dir->c_str());
  });
}

}  // namespace motiondb::cli
