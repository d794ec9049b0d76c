// Fuzzes DecodeFrameChunk. Input: 4 bytes choosing the expected frame and
// channel counts, 1 mode byte, then the body:
//   mode even: the body is a whole chunk without its checksum;
//   mode odd:  the body is a decompressed payload, which the target wraps in a
//              valid header, zstd frame and checksum (format/FORMAT.md).
// The checksum is always made valid, or the fuzzer would only ever test the
// checksum comparison; the odd mode gets past zstd, which is not instrumented
// (a system library), to the per-channel decoder. Whatever decodes must
// re-encode and decode to the same bits: the codec is lossless for every
// float32, not only for the ones its own encoder produces.
#include <xxhash.h>
#include <zstd.h>

#include <bit>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "format/frame_codec.h"
#include "format/varint.h"

namespace {

namespace fmt = motiondb::format;

// Small expected sizes keep each run fast; the size checks, not the sizes
// themselves, are what can go wrong.
constexpr uint32_t kMaxFuzzFrames = 4096;
constexpr uint32_t kMaxFuzzChannels = 256;

void AppendChecksum(std::string* chunk) {
  fmt::PutFixed32(chunk, static_cast<uint32_t>(XXH3_64bits(chunk->data(), chunk->size())));
}

std::string WrapPayload(std::string_view payload, uint32_t frames, uint32_t channels) {
  std::string chunk(1, static_cast<char>(fmt::kFrameChunkVersion));
  fmt::PutVarint64(&chunk, frames);
  fmt::PutVarint64(&chunk, channels);
  fmt::PutVarint64(&chunk, payload.size());
  const size_t header = chunk.size();
  chunk.resize(header + ZSTD_compressBound(payload.size()));
  const size_t n = ZSTD_compress(chunk.data() + header, chunk.size() - header, payload.data(),
                                 payload.size(), 1);
  if (ZSTD_isError(n)) std::abort();
  chunk.resize(header + n);
  return chunk;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 5) return 0;
  const uint32_t frames = (uint32_t{data[0]} | uint32_t{data[1]} << 8) % (kMaxFuzzFrames + 1);
  const uint32_t channels = (uint32_t{data[2]} | uint32_t{data[3]} << 8) % (kMaxFuzzChannels + 1);
  const bool wrap = data[4] & 1;
  const std::string_view body(reinterpret_cast<const char*>(data) + 5, size - 5);
  std::string chunk = wrap ? WrapPayload(body, frames, channels) : std::string(body);
  AppendChecksum(&chunk);

  std::vector<float> values;
  if (!fmt::DecodeFrameChunk(chunk, frames, channels, &values).ok()) return 0;
  if (values.size() != size_t{frames} * channels) std::abort();

  std::string again;
  if (!fmt::EncodeFrameChunk(values, frames, channels, 1, &again).ok()) std::abort();
  std::vector<float> back;
  if (!fmt::DecodeFrameChunk(again, frames, channels, &back).ok()) std::abort();
  for (size_t i = 0; i < values.size(); ++i) {
    if (std::bit_cast<uint32_t>(back[i]) != std::bit_cast<uint32_t>(values[i])) std::abort();
  }
  return 0;
}
