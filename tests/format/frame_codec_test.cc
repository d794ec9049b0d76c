// Round trips of the frame codec on synthetic and adversarial floats, and its
// behaviour on damaged chunks (every byte flip and every truncation).
#include "format/frame_codec.h"

#include <gtest/gtest.h>
#include <xxhash.h>
#include <zstd.h>

#include <bit>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>

#include "format/channel_codec.h"
#include "format/varint.h"

namespace motiondb::format {
namespace {

// A fast level keeps the tests quick; the layout is the same at every level.
constexpr int kTestLevel = 3;

float FromBits(uint32_t bits) { return std::bit_cast<float>(bits); }

// Values as a text exporter would print and re-read them (printf, then strtof).
float Printed(double v, const char* format) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return std::strtof(buf, nullptr);
}

// A smooth joint-angle-like signal: a few sinusoids, degrees.
double Smooth(uint32_t frame, uint32_t channel) {
  const double t = frame / 30.0;
  return 40 * std::sin(1.3 * t + channel) + 7 * std::sin(4.1 * t + 2 * channel) + channel;
}

std::vector<float> PrintedChunk(uint32_t frames, uint32_t channels, const char* format) {
  std::vector<float> v(size_t{frames} * channels);
  for (uint32_t f = 0; f < frames; ++f) {
    for (uint32_t c = 0; c < channels; ++c) v[size_t{f} * channels + c] = Printed(Smooth(f, c), format);
  }
  return v;
}

std::string Encode(const std::vector<float>& values, uint32_t frames, uint32_t channels,
                   FrameChunkStats* stats = nullptr) {
  std::string chunk;
  Status s = EncodeFrameChunk(values, frames, channels, kTestLevel, &chunk, stats);
  EXPECT_TRUE(s.ok()) << s.ToString();
  return chunk;
}

// Encodes, decodes and compares bit patterns (NaN != NaN, so never floats).
void ExpectRoundTrip(const std::vector<float>& values, uint32_t frames, uint32_t channels,
                     FrameChunkStats* stats = nullptr) {
  const std::string chunk = Encode(values, frames, channels, stats);
  std::vector<float> back;
  Status s = DecodeFrameChunk(chunk, frames, channels, &back);
  ASSERT_TRUE(s.ok()) << s.ToString();
  ASSERT_EQ(back.size(), values.size());
  for (size_t i = 0; i < values.size(); ++i) {
    ASSERT_EQ(std::bit_cast<uint32_t>(back[i]), std::bit_cast<uint32_t>(values[i]))
        << "value " << i << " (frame " << i / channels << ", channel " << i % channels << ")";
  }
}

std::vector<float> SpecialValues() {
  return {FromBits(0x7fc00000), FromBits(0x7fc00001), FromBits(0xffa5a5a5),  // NaN payloads
          FromBits(0x7f800001),                                             // signalling NaN
          -0.0f, 0.0f, FromBits(0x00000001), FromBits(0x807fffff),          // denormals
          std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
          std::numeric_limits<float>::max(), -std::numeric_limits<float>::max(),
          std::numeric_limits<float>::min(), 1e-38f, 3e38f, 1e-45f, 0.1f, -123456789.0f,
          16777217.0f, 1.0f / 3.0f};
}

TEST(FrameCodec, EmptyChunksRoundTrip) {
  ExpectRoundTrip({}, 0, 0);
  ExpectRoundTrip({}, 0, 7);
  ExpectRoundTrip({}, 9, 0);
}

// A chunk around a hand-made payload (format/FORMAT.md: version, frames,
// channels and payload size as varints, the zstd frame, then the checksum:
// the low 32 bits of XXH3-64 of every byte before it).
std::string ChunkAround(const std::string& payload, uint32_t frames, uint32_t channels) {
  std::string chunk(1, static_cast<char>(kFrameChunkVersion));
  PutVarint64(&chunk, frames);
  PutVarint64(&chunk, channels);
  PutVarint64(&chunk, payload.size());
  const size_t header = chunk.size();
  chunk.resize(header + ZSTD_compressBound(payload.size()));
  const size_t n = ZSTD_compress(chunk.data() + header, chunk.size() - header, payload.data(), payload.size(), 1);
  EXPECT_FALSE(ZSTD_isError(n));
  chunk.resize(header + n);
  PutFixed32(&chunk, static_cast<uint32_t>(XXH3_64bits(chunk.data(), chunk.size())));
  return chunk;
}

// frame_codec_fuzz: a chunk of 0 frames and several channels made the decoder
// form data() + c on the empty output, a null pointer (clang's UBSan:
// "applying non-zero offset 4 to null pointer"; g++'s does not report it).
// The fuzzer's payload had two raw channels; here one channel of each mode.
TEST(FrameCodec, ZeroFramesOfSeveralChannelsDecodeToNothing) {
  std::string payload;
  payload.push_back(static_cast<char>(ChannelMode::kConstant));
  PutFixed32(&payload, 0x3f800000);  // its bits: 1.0f
  payload.push_back(static_cast<char>(ChannelMode::kDecimal));
  payload.push_back(0);  // predictor order
  payload.push_back(static_cast<char>(ChannelMode::kRaw));
  PutVarint64(&payload, 0);  // bits stream size; every other stream is empty at 0 frames
  std::vector<float> out(3, 1.0f);
  Status s = DecodeFrameChunk(ChunkAround(payload, 0, 3), 0, 3, &out);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_TRUE(out.empty());
  ExpectRoundTrip({}, 0, 2);
}

TEST(FrameCodec, OneFrameRoundTrips) {
  ExpectRoundTrip(SpecialValues(), 1, static_cast<uint32_t>(SpecialValues().size()));
}

TEST(FrameCodec, SpecialValuesInEveryPositionRoundTrip) {
  // One channel cycles through the specials, next to a decimal channel that
  // has them as outliers and a channel of alternating specials and zeros.
  const std::vector<float> specials = SpecialValues();
  const uint32_t frames = 3 * static_cast<uint32_t>(specials.size());
  std::vector<float> v;
  for (uint32_t f = 0; f < frames; ++f) {
    v.push_back(specials[f % specials.size()]);
    v.push_back(f % 7 == 3 ? specials[f % specials.size()] : Printed(Smooth(f, 1), "%.4f"));
    v.push_back(f % 2 ? specials[(f * 5) % specials.size()] : 0.0f);
  }
  ExpectRoundTrip(v, frames, 3);
}

TEST(FrameCodec, RandomBitsRoundTrip) {
  std::mt19937 rng(20240611);
  const uint32_t frames = 300, channels = 7;
  std::vector<float> v(frames * channels);
  for (float& x : v) x = FromBits(static_cast<uint32_t>(rng()));
  FrameChunkStats stats;
  ExpectRoundTrip(v, frames, channels, &stats);
  EXPECT_EQ(stats.raw_channels, channels);
}

TEST(FrameCodec, HugeAndTinyExponentsRoundTrip) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> exponent(-45, 38);
  const uint32_t frames = 200, channels = 4;
  std::vector<float> v(frames * channels);
  for (float& x : v) x = Printed(std::pow(10.0, exponent(rng)) * 1.2345, "%g");
  ExpectRoundTrip(v, frames, channels);
}

TEST(FrameCodec, ConstantChannelsAreStoredOnce) {
  const uint32_t frames = 500;
  const std::vector<float> constants = {0.0f, -0.0f, FromBits(0x7fc00123), 15.7357f, 1e-30f};
  std::vector<float> v;
  for (uint32_t f = 0; f < frames; ++f) v.insert(v.end(), constants.begin(), constants.end());
  FrameChunkStats stats;
  ExpectRoundTrip(v, frames, static_cast<uint32_t>(constants.size()), &stats);
  EXPECT_EQ(stats.constant_channels, constants.size());
  EXPECT_LT(stats.chunk_bytes, 100u);
}

TEST(FrameCodec, OneOddValueInADecimalChannelIsEscaped) {
  std::vector<float> v = PrintedChunk(400, 1, "%.4f");
  v[123] = 1.0f / 3.0f;  // needs 9 digits: the channel stays decimal, that value escapes
  FrameChunkStats stats;
  ExpectRoundTrip(v, 400, 1, &stats);
  EXPECT_EQ(stats.decimal_channels, 1u);
  EXPECT_EQ(stats.escaped_values, 1u);
}

TEST(FrameCodec, FixedDecimalsCompressWell) {
  const uint32_t frames = 1024, channels = 40;
  FrameChunkStats stats;
  ExpectRoundTrip(PrintedChunk(frames, channels, "%.4f"), frames, channels, &stats);
  EXPECT_EQ(stats.decimal_channels, channels);
  EXPECT_EQ(stats.escaped_values, 0u);
  // A smooth signal at 1e-4 resolution has second differences of a few
  // hundred units: ~2 bytes per value is what the model allows.
  EXPECT_LT(stats.chunk_bytes, 2u * frames * channels);
}

TEST(FrameCodec, SignificantDigitsCompressWell) {
  const uint32_t frames = 1024, channels = 40;
  FrameChunkStats stats;
  ExpectRoundTrip(PrintedChunk(frames, channels, "%g"), frames, channels, &stats);
  EXPECT_EQ(stats.decimal_channels, channels);
  EXPECT_LT(stats.escaped_values, uint64_t{frames} * channels / 100);
  EXPECT_LT(stats.chunk_bytes, 2u * frames * channels);
}

TEST(FrameCodec, FullPrecisionFloatsRoundTrip) {
  // Computed values never printed as text (an exporter writing "%.9g").
  const uint32_t frames = 256, channels = 6;
  std::vector<float> v(frames * channels);
  for (uint32_t i = 0; i < v.size(); ++i) v[i] = static_cast<float>(Smooth(i / channels, i % channels));
  ExpectRoundTrip(v, frames, channels);
}

TEST(FrameCodec, EncodeRejectsBadArguments) {
  std::string chunk;
  std::vector<float> v(10);
  EXPECT_TRUE(EncodeFrameChunk(v, 3, 3, kTestLevel, &chunk).IsInvalidArgument());
  EXPECT_TRUE(EncodeFrameChunk(v, 5, 2, 0, &chunk).IsInvalidArgument());
  EXPECT_TRUE(EncodeFrameChunk(v, 5, 2, 99, &chunk).IsInvalidArgument());
}

TEST(FrameCodec, DecodeRejectsUnexpectedSizes) {
  const std::string chunk = Encode(PrintedChunk(10, 3, "%.4f"), 10, 3);
  std::vector<float> out;
  EXPECT_TRUE(DecodeFrameChunk(chunk, 11, 3, &out).IsCorruption());
  EXPECT_TRUE(DecodeFrameChunk(chunk, 10, 2, &out).IsCorruption());
  FrameChunkHeader header;
  ASSERT_TRUE(ReadFrameChunkHeader(chunk, &header).ok());
  EXPECT_EQ(header.version, kFrameChunkVersion);
  EXPECT_EQ(header.frame_count, 10u);
  EXPECT_EQ(header.channel_count, 3u);
}

TEST(FrameCodec, NewerVersionIsNotSupported) {
  std::string chunk = Encode(PrintedChunk(4, 2, "%.4f"), 4, 2);
  chunk[0] = static_cast<char>(kFrameChunkVersion + 1);
  std::vector<float> out;
  EXPECT_TRUE(DecodeFrameChunk(chunk, 4, 2, &out).IsNotSupported());
}

// A small chunk with every channel mode, constants and escapes.
std::vector<float> MixedChunk(uint32_t frames) {
  std::vector<float> v;
  for (uint32_t f = 0; f < frames; ++f) {
    v.push_back(Printed(Smooth(f, 0), "%.4f"));
    v.push_back(f == 5 ? 1.0f / 3.0f : Printed(Smooth(f, 1), "%g"));
    v.push_back(15.7357f);
    v.push_back(FromBits(0x3f800000u ^ (f * 2654435761u)));
  }
  return v;
}

TEST(FrameCodecCorruption, EveryByteFlipIsDetected) {
  const uint32_t frames = 24, channels = 4;
  const std::string chunk = Encode(MixedChunk(frames), frames, channels);
  std::vector<float> out;
  for (size_t i = 0; i < chunk.size(); ++i) {
    for (uint8_t mask : {0x01, 0x80, 0xff}) {
      std::string bad = chunk;
      bad[i] = static_cast<char>(bad[i] ^ mask);
      const Status s = DecodeFrameChunk(bad, frames, channels, &out);
      EXPECT_TRUE(s.IsCorruption() || (i == 0 && s.IsNotSupported()))
          << "byte " << i << " mask " << int{mask} << ": " << s.ToString();
    }
  }
}

TEST(FrameCodecCorruption, EveryTruncationIsDetected) {
  const uint32_t frames = 24, channels = 4;
  const std::string chunk = Encode(MixedChunk(frames), frames, channels);
  std::vector<float> out;
  for (size_t n = 0; n < chunk.size(); ++n) {
    EXPECT_TRUE(DecodeFrameChunk(std::string_view(chunk).substr(0, n), frames, channels, &out)
                    .IsCorruption())
        << "length " << n;
  }
  std::string longer = chunk + '\0';
  EXPECT_TRUE(DecodeFrameChunk(longer, frames, channels, &out).IsCorruption());
}

}  // namespace
}  // namespace motiondb::format
