// The two halves every FlatBuffer record shares: sealing a finished builder in
// the record envelope, and opening an envelope into a verified table; and the
// one check the FlatBuffers verifier leaves to its caller (ElementsAligned).
#pragma once

#include <flatbuffers/flatbuffers.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "format/record.h"
#include "motiondb/status.h"

namespace motiondb::store {

// FlatBuffers reads scalars in place, so a buffer must start on the alignment
// of its largest scalar: 8, for the double and ulong fields of fbs/*.fbs.
inline constexpr size_t kFlatBufferAlignment = alignof(uint64_t);
static_assert(alignof(double) <= kFlatBufferAlignment);

// A copy of `bytes` inside *scratch that starts on a kFlatBufferAlignment
// boundary. LMDB values are only 2-byte aligned, and std::string promises no
// alignment of its own (its short-string buffer lives inside the object), so
// the copy starts up to kFlatBufferAlignment - 1 bytes into *scratch.
inline std::string_view AlignedCopy(std::string_view bytes, std::string* scratch) {
  scratch->resize(bytes.size() + kFlatBufferAlignment - 1);
  const auto address = reinterpret_cast<uintptr_t>(scratch->data());
  const size_t pad = (kFlatBufferAlignment - address % kFlatBufferAlignment) % kFlatBufferAlignment;
  char* start = scratch->data() + pad;
  if (!bytes.empty()) std::memcpy(start, bytes.data(), bytes.size());
  return std::string_view(start, bytes.size());
}

// Opens the envelope of `value` (stored under `key`), copies the payload into
// `scratch` at an aligned address (AlignedCopy), and runs the FlatBuffers
// verifier. *out points into *scratch. Every record decoder opens its bytes
// here, so no decoder reads a FlatBuffer from the unaligned LMDB value.
template <typename Table>
Status OpenTable(format::RecordType type, std::string_view key, std::string_view value, std::string* scratch,
                 const Table** out) {
  std::string_view payload;
  MOTIONDB_RETURN_IF_ERROR(format::OpenRecord(type, key, value, &payload));
  const std::string_view buffer = AlignedCopy(payload, scratch);
  flatbuffers::Verifier verifier(reinterpret_cast<const uint8_t*>(buffer.data()), buffer.size());
  if (!verifier.VerifyBuffer<Table>(nullptr))
    return Status::Corruption(std::string(format::RecordTypeName(type)) + " record: schema check failed");
  *out = flatbuffers::GetRoot<Table>(buffer.data());
  return Status::OK();
}

// True when `v` is absent or its elements sit on their type's alignment.
// The FlatBuffers verifier (2.0, and still upstream: google/flatbuffers#8397)
// checks a vector's 4-byte length prefix for alignment but not the elements
// after it, so in bytes FlatBufferBuilder did not write a [double] or [ulong]
// can start 4 bytes off an 8-byte boundary, and Vector::Get would load it
// through a misaligned pointer (undefined behaviour). Elements of 4 bytes or
// fewer follow an aligned prefix and are always aligned. Relies on the buffer
// itself being aligned, which OpenTable ensures.
template <typename T>
bool ElementsAligned(const flatbuffers::Vector<T>* v) {
  return v == nullptr || reinterpret_cast<uintptr_t>(v->Data()) % alignof(T) == 0;
}

// The N elements of `v`; false when it is absent, holds another number of
// elements or is misaligned (ElementsAligned). The way to read a vector of
// 8-byte scalars from a record.
template <typename T, size_t N>
bool ReadArray(const flatbuffers::Vector<T>* v, std::array<T, N>* out) {
  if (v == nullptr || v->size() != N || !ElementsAligned(v)) return false;
  for (size_t i = 0; i < N; ++i) (*out)[i] = v->Get(static_cast<flatbuffers::uoffset_t>(i));
  return true;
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
