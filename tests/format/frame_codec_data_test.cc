// The frame codec on real captures: every Bandai Namco BVH, cut into chunks as
// the store cuts it, must decode bit for bit and beat zstd on the text.
#include <gtest/gtest.h>

#include <bit>
#include <fstream>
#include <sstream>

#include "engine/io/import.h"
#include "format/frame_codec.h"
#include "testing/test_env.h"

namespace motiondb::format {
namespace {

std::string ReadWhole(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Encodes and decodes `motion` chunk by chunk; returns the encoded bytes.
uint64_t RoundTripInChunks(const Motion& motion, const std::string& name) {
  const auto channels = static_cast<uint32_t>(motion.channel_count());
  uint64_t bytes = 0;
  for (uint32_t begin = 0; begin < motion.frame_count; begin += kDefaultChunkFrames) {
    const uint32_t frames = std::min(kDefaultChunkFrames, motion.frame_count - begin);
    std::span<const float> values(motion.values.data() + size_t{begin} * channels,
                                  size_t{frames} * channels);
    std::string chunk;
    Status s = EncodeFrameChunk(values, frames, channels, {}, &chunk);
    EXPECT_TRUE(s.ok()) << name << ": " << s.ToString();
    std::vector<float> back;
    s = DecodeFrameChunk(chunk, frames, channels, &back);
    EXPECT_TRUE(s.ok()) << name << ": " << s.ToString();
    if (back.size() != values.size()) return bytes;
    for (size_t i = 0; i < values.size(); ++i) {
      if (std::bit_cast<uint32_t>(back[i]) != std::bit_cast<uint32_t>(values[i])) {
        ADD_FAILURE() << name << ": frame " << begin + i / channels << " channel "
                      << i % channels << " differs";
        return bytes;
      }
    }
    bytes += chunk.size();
  }
  return bytes;
}

TEST(FrameCodecData, EveryBandaiCaptureRoundTripsAndShrinks) {
  MOTIONDB_REQUIRE_DATA();
  const auto files = motiondb::testing::FilesUnder(motiondb::testing::DataDir() / "bandai", {".bvh"});
  ASSERT_FALSE(files.empty());
  uint64_t text_bytes = 0, chunk_bytes = 0;
  for (const auto& path : files) {
    const std::string text = ReadWhole(path);
    Motion motion;
    Status s = io::ReadBvh(text, path.filename().string(), io::ImportLimits{}, &motion);
    ASSERT_TRUE(s.ok()) << s.ToString();
    text_bytes += text.size();
    chunk_bytes += RoundTripInChunks(motion, path.filename().string());
  }
  // The text holds ~10 bytes per value; the chunks must be far below that
  // (zstd -19 of the text itself is ~17% of it).
  EXPECT_LT(chunk_bytes, text_bytes / 6);
}

}  // namespace
}  // namespace motiondb::format
