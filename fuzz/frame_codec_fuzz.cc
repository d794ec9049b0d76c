// Fuzzes DecodeFrameChunk. Input: 4 bytes choosing the expected frame and
// channel counts, 1 mode byte, then the body:
//   mode even: the body is a whole chunk (any version) without its checksum;
//   mode odd, bit 1 clear: the body is a version 1 decompressed payload,
//              which the target wraps in a valid header, zstd frame and
//              checksum (format/FORMAT.md);
//   mode odd, bit 1 set: the body is version 2's six streams, each a varint
//              size and its bytes (the last takes what is left), which the
//              target wraps in a valid header, one zstd frame per stream
//              and the checksum.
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

void AppendZstd(std::string_view in, std::string* out) {
  const size_t at = out->size();
  out->resize(at + ZSTD_compressBound(in.size()));
  const size_t n = ZSTD_compress(out->data() + at, out->size() - at, in.data(), in.size(), 1);
  if (ZSTD_isError(n)) std::abort();
  out->resize(at + n);
}

std::string Header(uint8_t version, uint32_t frames, uint32_t channels) {
  std::string chunk(1, static_cast<char>(version));
  fmt::PutVarint64(&chunk, frames);
  fmt::PutVarint64(&chunk, channels);
  return chunk;
}

std::string WrapVersion1(std::string_view payload, uint32_t frames, uint32_t channels) {
  std::string chunk = Header(1, frames, channels);
  fmt::PutVarint64(&chunk, payload.size());
  AppendZstd(payload, &chunk);
  return chunk;
}

std::string WrapVersion2(std::string_view body, uint32_t frames, uint32_t channels) {
  std::string chunk = Header(2, frames, channels);
  for (int i = 0; i < 6; ++i) {
    uint64_t size = body.size();
    if (i < 5 && !(fmt::GetVarint64(&body, &size) && size <= body.size())) size = body.size();
    const std::string_view stream = body.substr(0, size);
    body.remove_prefix(size);
    fmt::PutVarint64(&chunk, stream.size());
    chunk.push_back(1);  // one zstd frame
    std::string frame;
    AppendZstd(stream, &frame);
    fmt::PutVarint64(&chunk, frame.size());
    chunk += frame;
  }
  return chunk;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 5) return 0;
  const uint32_t frames = (uint32_t{data[0]} | uint32_t{data[1]} << 8) % (kMaxFuzzFrames + 1);
  const uint32_t channels = (uint32_t{data[2]} | uint32_t{data[3]} << 8) % (kMaxFuzzChannels + 1);
  const bool wrap = data[4] & 1, streams = data[4] & 2;
  const std::string_view body(reinterpret_cast<const char*>(data) + 5, size - 5);
  std::string chunk = !wrap     ? std::string(body)
                      : streams ? WrapVersion2(body, frames, channels)
                                : WrapVersion1(body, frames, channels);
  AppendChecksum(&chunk);

  std::vector<float> values;
  if (!fmt::DecodeFrameChunk(chunk, frames, channels, &values).ok()) return 0;
  if (values.size() != size_t{frames} * channels) std::abort();

  std::string again;
  if (!fmt::EncodeFrameChunk(values, frames, channels, {fmt::kFrameChunkVersion, 1}, &again).ok()) {
    std::abort();
  }
  std::vector<float> back;
  if (!fmt::DecodeFrameChunk(again, frames, channels, &back).ok()) std::abort();
  for (size_t i = 0; i < values.size(); ++i) {
    if (std::bit_cast<uint32_t>(back[i]) != std::bit_cast<uint32_t>(values[i])) std::abort();
  }
  return 0;
}
