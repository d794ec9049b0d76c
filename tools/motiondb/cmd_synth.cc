// motiondb synth OUTDIR [--count N] [--seed S] [--rig R ...]: labelled procedural captures.
// motiondb variants SRC OUTDIR [--per-take N]: plausible relatives of real captures.
#include <cstdio>

#include "tools/motiondb/cli.h"
#include "tools/synth/synth.h"
#include "tools/synth/variants.h"

namespace motiondb::cli {

namespace {

// Ten million files is beyond any test collection; more is a typo.
constexpr uint64_t kMaxCount = 10000000;

struct SynthArgs {
  std::string dir;
  synth::SynthOptions options;
  std::string rig = "standard", rest_frames = "identity";
};

std::vector<std::string> RigChoices() {
  std::vector<std::string> names = {"mixed"};
  for (int i = 0; i < synth::kNamingSchemeCount; ++i)
    names.emplace_back(synth::NamingSchemeName(static_cast<synth::NamingScheme>(i)));
  return names;
}

std::vector<std::string> RestFramesChoices() {
  std::vector<std::string> names;
  for (int i = 0; i < synth::kRestFramesCount; ++i)
    names.emplace_back(synth::RestFramesName(static_cast<synth::RestFrames>(i)));
  return names;
}

int Run(SynthArgs& a, bool tuned) {
  synth::SynthOptions& o = a.options;
  o.mixed_rigs = a.rig == "mixed";
  if (o.mixed_rigs && tuned)
    return Report("synth", Status::InvalidArgument("--rig mixed chooses the rest frames, scale and helpers itself")),
           kExitUsage;
  if (!o.mixed_rigs) synth::ParseNamingScheme(a.rig, &o.rig.naming);
  synth::ParseRestFrames(a.rest_frames, &o.rig.rest_frames);
  Status s = synth::ValidateOptions(o);
  if (!s.ok()) return Report("synth", s), kExitUsage;
  ProgressBar bar("synth");
  s = synth::WriteDataset(a.dir, o, [&](uint64_t done, uint64_t total) { bar.Update(done, total); });
  bar.Finish();
  if (!s.ok()) return Report("synth", s);
  std::printf("wrote %u sequences and labels.tsv to %s\n", o.count, Printable(a.dir).c_str());
  return kExitOk;
}

}  // namespace

void AddSynth(CLI::App& app, Outcome& out) {
  auto* cmd = app.add_subcommand("synth", "Write labelled synthetic BVH captures and a labels.tsv");
  auto a = std::make_shared<SynthArgs>();
  synth::SynthOptions& o = a->options;
  cmd->add_option("OUTDIR", a->dir, "Output directory (created)")->required();
  cmd->add_option("--count", o.count, "Number of sequences")->capture_default_str()->check(WholeIn(1, kMaxCount));
  cmd->add_option("--seed", o.seed, "Random seed (same seed, same files)")
      ->capture_default_str()
      ->check(WholeIn(0, UINT64_MAX));
  cmd->add_option("--fps", o.fps, "Frames per second")->capture_default_str()->check(RealIn(0, 1000, true));
  cmd->add_option("--chain-fraction", o.chain_fraction, "Share of sequences that chain several classes")
      ->capture_default_str()
      ->check(RealIn(0, 1));
  cmd->add_option("--noise", o.noise, "Scale of the smooth perturbations")->capture_default_str()->check(RealIn(0, 10));
  cmd->add_option("--rig", a->rig,
                  "Rig convention of the files: joint names as Mixamo, Character Creator (cc), 3ds Max Biped, "
                  "Blender, Unreal, anatomical, none (anonymous); mixed: every convention in turn, with every "
                  "kind of rest frames, units and helpers")
      ->capture_default_str()
      ->check(CLI::IsMember(RigChoices()));
  auto* frames = cmd->add_option("--rest-frames", a->rest_frames,
                                 "Joint frames at rest: identity (the zero pose stands), along-x or along-y "
                                 "(each bone along its joint's local axis, the zero pose folded), random")
                     ->capture_default_str()
                     ->check(CLI::IsMember(RestFramesChoices()));
  auto* scale = cmd->add_option("--rig-scale", o.rig.scale, "Length unit factor (0.01: centimetres to metres)")
                    ->capture_default_str()
                    ->check(RealIn(0, 1000, true));
  auto* helpers = cmd->add_flag("--rig-helpers", o.rig.helpers,
                                "Add twist joints, fingers and a joint above the pelvis where the convention has one");
  cmd->callback([&out, a, frames, scale, helpers] {
    const bool tuned = frames->count() + scale->count() + helpers->count() > 0;
    out.exit_code = Run(*a, tuned);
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
  // The ranges of ValidateVariantOptions (tools/synth/variants.h), checked as typed.
  cmd->add_option("--per-take", o->per_take, "Variants of each capture")
      ->capture_default_str()
      ->check(WholeIn(1, 100000));
  cmd->add_option("--seed", o->seed, "Random seed (same seed, same files)")
      ->capture_default_str()
      ->check(WholeIn(0, UINT64_MAX));
  cmd->add_option("--tempo-min", o->tempo_min, "Slowest playback speed factor")
      ->capture_default_str()
      ->check(RealIn(0.1, 10));
  cmd->add_option("--tempo-max", o->tempo_max, "Fastest playback speed factor")
      ->capture_default_str()
      ->check(RealIn(0.1, 10));
  cmd->add_option("--body-scale", o->body_scale, "Whole-body scale range (+-)")
      ->capture_default_str()
      ->check(RealIn(0, 0.5));
  cmd->add_option("--noise", o->noise_degrees, "Smooth joint-angle noise, degrees")
      ->capture_default_str()
      ->check(RealIn(0, 30));
  cmd->add_option("--max-trim", o->max_trim, "Largest share of frames cut from the start")
      ->capture_default_str()
      ->check(RealIn(0, 0.5));
  cmd->callback([&out, src, dir, labels, o] {
    Status s = synth::ValidateVariantOptions(*o);
    if (!s.ok()) return void(out.exit_code = (Report("variants", s), kExitUsage));
    ProgressBar bar("variants");
    s = synth::WriteVariants(*src, *labels, *dir, *o, [&](uint64_t done, uint64_t total) { bar.Update(done, total); });
    bar.Finish();
    if (!s.ok()) return void(out.exit_code = Report("variants", s));
    std::printf("wrote %u variants of each capture and labels.tsv to %s\n", o->per_take, Printable(*dir).c_str());
  });
}

}  // namespace motiondb::cli
