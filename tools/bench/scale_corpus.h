// The captures scale_bench ingests: item i of a numbered corpus, loaded on
// demand so that 100,000 captures never sit in memory at once.
//   SyntheticCorpus  sequence i of tools/synth's generator (deterministic:
//                    item i is the same in every process and run)
//   FolderCorpus     the capture files of a folder (e.g. Bandai dataset-2), in
//                    ingest order (sorted by path)
// Load returns the importer's or generator's error; it never throws.
// Thread safety: Load is const and may run concurrently.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "motiondb/motion.h"
#include "motiondb/status.h"

namespace motiondb::bench {

struct CorpusItem {
  std::string name;  // unique within the corpus: the sequence's name when ingested
  Motion motion;
};

class Corpus {
 public:
  virtual ~Corpus() = default;
  virtual size_t size() const = 0;
  virtual std::string label() const = 0;  // "synthetic", "dataset-2", ...
  virtual Status Load(size_t index, CorpusItem* out) const = 0;
};

// `count` synthetic single-class captures of min_seconds..max_seconds (seed 1).
std::unique_ptr<Corpus> SyntheticCorpus(size_t count, double min_seconds, double max_seconds);

// Every capture file below `folder`. NotFound when there is none.
Status FolderCorpus(const std::filesystem::path& folder, std::unique_ptr<Corpus>* out);

}  // namespace motiondb::bench
