// The JSON objects of `motiondb dump` (Database::Dump): one per record, each
// with a "table" member naming the sub-database it came from. dump.cc writes
// the store's records, dump_index.cc the index's; load.cc reads the store's
// back (`motiondb load`), so every field of a store record is printed
// losslessly: doubles as the shortest text that reads back the same, tags as
// [key, value] pairs in stored order. FORMAT.md ("Dump") specifies the lines.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/index/index_records.h"
#include "format/keys.h"
#include "motiondb/motion.h"

namespace motiondb::dump {

// The version of the dump's lines (its header {"motiondb_dump": N}): 2 since
// tags became pairs and sequences print their landmarks (load reads 2 only).
inline constexpr int kDumpVersion = 2;

// The double whose shortest decimal form is the float's shortest form, so the
// JSON shows "93.984", not "93.98400115966797", and reads back as the same float.
double ShortestAsDouble(float v);

// [[key, value], ...] in stored order (duplicates kept).
nlohmann::json TagsJson(const Tags& tags);

// `j` as JSON text (compact, or indented by `indent` spaces). Names and tags
// are stored as the bytes the capture gave (a Latin-1 joint name of an old
// rig stays as it was), but JSON text must be UTF-8: bytes that are not valid
// UTF-8 are written as U+FFFD instead of failing. Only the text shown is
// affected; the record and `export` keep the bytes.
std::string JsonText(const nlohmann::json& j, int indent = -1);

// Index records (FORMAT.md "Index"), decoded and verified by index_records.h.
nlohmann::json IndexMetaJson(const index::IndexMeta& meta);
nlohmann::json SequenceIndexJson(const index::SequenceIndex& s);
// shape: frame by frame, kSignatureDims values each (FORMAT.md SignatureRecord).
nlohmann::json SignatureJson(uint64_t sequence_id, const features::SequenceSignature& s);
nlohmann::json SummaryBlockJson(const index::SummaryBlock& b);
nlohmann::json PatternJson(const index::PatternRow& p);
nlohmann::json PatternListJson(const index::PatternList& l);
// One posting chunk, with the node and pattern of its key.
nlohmann::json PostingJson(const format::PostingChunkKeyParts& key, const std::vector<index::PostingEntry>& entries);

}  // namespace motiondb::dump
