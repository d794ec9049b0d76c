// The JSON objects of `motiondb dump` (Database::Dump): one per record, each
// with a "table" member naming the sub-database it came from. dump.cc writes
// the store's records, dump_index.cc the index's.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

#include "engine/index/index_records.h"
#include "format/keys.h"
#include "motiondb/motion.h"

namespace motiondb::dump {

// The double whose shortest decimal form is the float's shortest form, so the
// JSON shows "93.984", not "93.98400115966797", and reads back as the same float.
double ShortestAsDouble(float v);

nlohmann::json TagsJson(const Tags& tags);

// Index records (FORMAT.md "Index"), decoded and verified by index_records.h.
nlohmann::json IndexMetaJson(const index::IndexMeta& meta);
nlohmann::json SequenceIndexJson(const index::SequenceIndex& s);
nlohmann::json PatternJson(const index::PatternRow& p);
nlohmann::json PatternListJson(const index::PatternList& l);
// One posting chunk, with the node and pattern of its key.
nlohmann::json PostingJson(const format::PostingChunkKeyParts& key, const std::vector<index::PostingEntry>& entries);

}  // namespace motiondb::dump
