// The two halves every FlatBuffer record shares: sealing a finished builder in
// the record envelope, and opening an envelope into a verified table.
#pragma once

#include <flatbuffers/flatbuffers.h>

#include <string>
#include <string_view>

#include "format/record.h"
#include "motiondb/status.h"

namespace motiondb::store {

// Opens the envelope of `value` (stored under `key`), copies the payload to
// `scratch` so FlatBuffers reads aligned memory (LMDB values are only 2-byte
// aligned), and runs the FlatBuffers verifier. *out points into *scratch.
template <typename Table>
Status OpenTable(format::RecordType type, std::string_view key, std::string_view value, std::string* scratch,
                 const Table** out) {
  std::string_view payload;
  MOTIONDB_RETURN_IF_ERROR(format::OpenRecord(type, key, value, &payload));
  scratch->assign(payload.data(), payload.size());
  flatbuffers::Verifier verifier(reinterpret_cast<const uint8_t*>(scratch->data()), scratch->size());
  if (!verifier.VerifyBuffer<Table>(nullptr))
    return Status::Corruption(std::string(format::RecordTypeName(type)) + " record: schema check failed");
  *out = flatbuffers::GetRoot<Table>(scratch->data());
  return Status::OK();
}

// The finished builder's buffer in a record envelope for `key`.
inline std::string SealBuilder(flatbuffers::FlatBufferBuilder& b, format::RecordType type, std::string_view key) {
  return format::SealRecord(type, key,
                            std::string_view(reinterpret_cast<const char*>(b.GetBufferPointer()), b.GetSize()));
}

// Corruption "<type> record: <why>".
inline Status BadRecord(format::RecordType type, const std::string& why) {
  return Status::Corruption(std::string(format::RecordTypeName(type)) + " record: " + why);
}

}  // namespace motiondb::store
