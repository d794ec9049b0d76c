# The synthetic motion generator: procedural captures with ground-truth labels
# for the README demo, tests, benchmarks and evaluation (see synth.h).
motiondb_stage(motiondb_synth
  SOURCES
    body.cc
    classes.cc
    locomotion.cc
    gestures.cc
    actions.cc
    solver.cc
    generate.cc
    dataset.cc
    rig_variant.cc
  DEPS motiondb_io motiondb_core)

# Variants of real captures for larger retrieval collections (variants.h).
motiondb_stage(motiondb_variants
  SOURCES variants.cc
  DEPS motiondb_ingest motiondb_io motiondb_core)
