// Key/value tags <-> the KeyValue vectors of fbs/records.fbs, shared by every
// record that carries tags or parameters (sequences, meta, index meta).
#pragma once

#include <flatbuffers/flatbuffers.h>

#include <vector>

#include "motiondb/options.h"
#include "records_generated.h"

namespace motiondb::store {

inline flatbuffers::Offset<flatbuffers::Vector<flatbuffers::Offset<fbs::KeyValue>>> BuildTags(
    flatbuffers::FlatBufferBuilder& b, const Tags& tags) {
  std::vector<flatbuffers::Offset<fbs::KeyValue>> out;
  for (const auto& [k, v] : tags) out.push_back(fbs::CreateKeyValue(b, b.CreateString(k), b.CreateString(v)));
  return b.CreateVector(out);
}

inline Tags ReadTags(const flatbuffers::Vector<flatbuffers::Offset<fbs::KeyValue>>* tags) {
  Tags out;
  if (!tags) return out;
  for (const fbs::KeyValue* kv : *tags)
    out.emplace_back(kv->key() ? kv->key()->str() : std::string(), kv->value() ? kv->value()->str() : std::string());
  return out;
}

}  // namespace motiondb::store
