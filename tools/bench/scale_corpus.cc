#include "tools/bench/scale_corpus.h"

#include "motiondb/ingest.h"
#include "engine/io/import.h"
#include "tools/synth/synth.h"

namespace motiondb::bench {

namespace {

class Synthetic : public Corpus {
 public:
  Synthetic(size_t count, double min_seconds, double max_seconds) : count_(count) {
    options_.count = static_cast<uint32_t>(count);
    options_.min_seconds = min_seconds;
    options_.max_seconds = max_seconds;
    // A clip of a few seconds holds one action: chaining 2-4 classes into it
    // would leave each part too short to be a motion of its class.
    options_.chain_fraction = 0;
  }
  size_t size() const override { return count_; }
  std::string label() const override { return "synthetic"; }
  Status Load(size_t index, CorpusItem* out) const override {
    MOTIONDB_RETURN_IF_ERROR(synth::ValidateOptions(options_));
    synth::SynthSequence seq = synth::Generate(index, options_);
    out->name = std::move(seq.name);
    out->motion = std::move(seq.motion);
    return Status::OK();
  }

 private:
  size_t count_;
  synth::SynthOptions options_;
};

class Folder : public Corpus {
 public:
  Folder(std::string label, std::vector<ingest::PlannedFile> files)
      : label_(std::move(label)), files_(std::move(files)) {}
  size_t size() const override { return files_.size(); }
  std::string label() const override { return label_; }
  Status Load(size_t index, CorpusItem* out) const override {
    out->name = files_[index].name;
    return io::ImportFile(files_[index].path, {}, &out->motion);
  }

 private:
  std::string label_;
  std::vector<ingest::PlannedFile> files_;
};

}  // namespace

std::unique_ptr<Corpus> SyntheticCorpus(size_t count, double min_seconds, double max_seconds) {
  return std::make_unique<Synthetic>(count, min_seconds, max_seconds);
}

Status FolderCorpus(const std::filesystem::path& folder, std::unique_ptr<Corpus>* out) {
  std::vector<ingest::PlannedFile> files;
  MOTIONDB_RETURN_IF_ERROR(ingest::PlanPaths({folder.string()}, &files));
  *out = std::make_unique<Folder>(folder.filename().string(), std::move(files));
  return Status::OK();
}

}  // namespace motiondb::bench
