// Building the whole index from the stored captures (`motiondb index build`).
//
// The heavy work (features, ISOMAP, QT) runs on a read snapshot; then one write
// transaction replaces every index record. If captures were ingested or removed
// in between, the build starts over (up to a few times), so the committed index
// always describes exactly the sequences stored with it.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "engine/index/params.h"
#include "engine/store/lmdb_env.h"
#include "motiondb/status.h"

namespace motiondb::index {

struct BuildReport {
  uint64_t sequences = 0;
  uint64_t segments = 0;           // over all nodes
  uint64_t patterns = 0;           // over all nodes
  uint64_t exact_segments = 0;     // clustered by exact QT; the rest joined as at ingest
  double analysis_seconds = 0;     // features + segmentation
  double clustering_seconds = 0;   // QT + merge
  double assign_seconds = 0;       // segments outside the exact sets
  double write_seconds = 0;
  std::vector<std::string> skipped;  // sequences that could not be analysed, with why
};

// (done, total, stage) where stage is "analyse", "cluster" or "write".
using BuildProgress = std::function<void(size_t, size_t, const char*)>;

Status BuildIndex(store::Env& env, const IndexParams& params, const BuildProgress& progress,
                  BuildReport* report);

}  // namespace motiondb::index
