// Checksums of stored records (LMDB keeps none) and content hashes of captures.
// Both are XXH3-64 (libxxhash): fast, well-distributed, stable across versions.
// See format/FORMAT.md, "Record envelope".
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

namespace motiondb::format {

// Streaming XXH3-64 over several byte ranges (used for content hashes).
class Hasher {
 public:
  Hasher();
  ~Hasher();
  Hasher(const Hasher&) = delete;
  Hasher& operator=(const Hasher&) = delete;
  void Update(const void* data, size_t size);
  void Update(std::string_view s) { Update(s.data(), s.size()); }
  template <typename T>
  void UpdatePod(const T& v) { Update(&v, sizeof v); }
  uint64_t Digest() const;

 private:
  void* state_;
};

// XXH3-64 of one range, seeded (the seed separates record types).
uint64_t Hash64(const void* data, size_t size, uint64_t seed = 0);

}  // namespace motiondb::format
