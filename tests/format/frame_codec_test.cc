// Round trips of the frame codec on synthetic and adversarial floats, in every
// chunk version it writes, and its behaviour on damaged chunks (every byte
// flip and every truncation); a version 1 chunk written by the version 1
// encoder still decodes.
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

// Every version the encoder can write. Version 1 at a fast level keeps the
// tests quick; its layout is the same at every level.
const std::vector<FrameChunkOptions> kEveryVersion = {{1, 3}, {2, 0}};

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
                   FrameChunkStats* stats = nullptr, const FrameChunkOptions& options = {}) {
  std::string chunk;
  Status s = EncodeFrameChunk(values, frames, channels, options, &chunk, stats);
  EXPECT_TRUE(s.ok()) << s.ToString();
  return chunk;
}

void ExpectSameBits(const std::vector<float>& back, std::span<const float> values,
                    uint32_t channels) {
  ASSERT_EQ(back.size(), values.size());
  for (size_t i = 0; i < values.size(); ++i) {
    ASSERT_EQ(std::bit_cast<uint32_t>(back[i]), std::bit_cast<uint32_t>(values[i]))
        << "value " << i << " (frame " << i / channels << ", channel " << i % channels << ")";
  }
}

// Encodes in every version, decodes and compares bit patterns (NaN != NaN,
// so never floats). *stats: the current version's.
void ExpectRoundTrip(const std::vector<float>& values, uint32_t frames, uint32_t channels,
                     FrameChunkStats* stats = nullptr) {
  for (const FrameChunkOptions& options : kEveryVersion) {
    SCOPED_TRACE("version " + std::to_string(options.version));
    FrameChunkStats version_stats;
    const std::string chunk = Encode(values, frames, channels, &version_stats, options);
    std::vector<float> back;
    Status s = DecodeFrameChunk(chunk, frames, channels, &back);
    ASSERT_TRUE(s.ok()) << s.ToString();
    ExpectSameBits(back, values, channels);
    FrameChunkHeader header;
    ASSERT_TRUE(ReadFrameChunkHeader(chunk, &header).ok());
    EXPECT_EQ(header.version, options.version);
    EXPECT_EQ(header.payload_bytes, version_stats.payload_bytes);
    if (stats != nullptr && options.version == kFrameChunkVersion) *stats = version_stats;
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

void AppendChecksum(std::string* chunk) {
  PutFixed32(chunk, static_cast<uint32_t>(XXH3_64bits(chunk->data(), chunk->size())));
}

// A version 1 chunk around a hand-made payload (format/FORMAT.md: version,
// frames, channels and payload size as varints, the zstd frame, then the
// checksum: the low 32 bits of XXH3-64 of every byte before it).
std::string ChunkAround(const std::string& payload, uint32_t frames, uint32_t channels) {
  std::string chunk(1, '\x01');
  PutVarint64(&chunk, frames);
  PutVarint64(&chunk, channels);
  PutVarint64(&chunk, payload.size());
  const size_t header = chunk.size();
  chunk.resize(header + ZSTD_compressBound(payload.size()));
  const size_t n = ZSTD_compress(chunk.data() + header, chunk.size() - header, payload.data(), payload.size(), 1);
  EXPECT_FALSE(ZSTD_isError(n));
  chunk.resize(header + n);
  AppendChecksum(&chunk);
  return chunk;
}

// A version 2 chunk around hand-made streams (descriptors, exponents,
// lengths, bits, raw, escapes), each stored as it is, or in a zstd frame
// where `zstd` says so.
std::string Version2Around(const std::vector<std::string>& streams, uint32_t frames,
                           uint32_t channels, std::vector<bool> zstd = {}) {
  zstd.resize(streams.size());
  std::string chunk(1, '\x02');
  PutVarint64(&chunk, frames);
  PutVarint64(&chunk, channels);
  for (size_t i = 0; i < streams.size(); ++i) {
    PutVarint64(&chunk, streams[i].size());
    chunk.push_back(zstd[i] ? 1 : 0);
    if (!zstd[i]) {
      chunk += streams[i];
      continue;
    }
    std::string frame(ZSTD_compressBound(streams[i].size()), '\0');
    const size_t n = ZSTD_compress(frame.data(), frame.size(), streams[i].data(), streams[i].size(), 1);
    EXPECT_FALSE(ZSTD_isError(n));
    frame.resize(n);
    PutVarint64(&chunk, frame.size());
    chunk += frame;
  }
  AppendChecksum(&chunk);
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
  // The same in version 2: the descriptors without the bits-size varint.
  payload.pop_back();
  out.assign(3, 1.0f);
  s = DecodeFrameChunk(Version2Around({payload, "", "", "", "", ""}, 0, 3), 0, 3, &out);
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
  // Noise no level shrinks is stored: a few header bytes over the floats.
  EXPECT_LE(stats.chunk_bytes, 4u * frames * channels + 64);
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
  EXPECT_TRUE(EncodeFrameChunk(v, 3, 3, {}, &chunk).IsInvalidArgument());
  EXPECT_TRUE(EncodeFrameChunk(v, 5, 2, {kFrameChunkVersion, -1}, &chunk).IsInvalidArgument());
  EXPECT_TRUE(EncodeFrameChunk(v, 5, 2, {kFrameChunkVersion, 99}, &chunk).IsInvalidArgument());
  EXPECT_TRUE(EncodeFrameChunk(v, 5, 2, {0, 0}, &chunk).IsInvalidArgument());
  EXPECT_TRUE(EncodeFrameChunk(v, 5, 2, {kFrameChunkVersion + 1, 0}, &chunk).IsInvalidArgument());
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
  chunk[0] = 0;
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

void ExpectEveryByteFlipDetected(const FrameChunkOptions& options) {
  SCOPED_TRACE("version " + std::to_string(options.version));
  const uint32_t frames = 24, channels = 4;
  const std::string chunk = Encode(MixedChunk(frames), frames, channels, nullptr, options);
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

TEST(FrameCodecCorruption, EveryByteFlipIsDetected) {
  for (const FrameChunkOptions& options : kEveryVersion) ExpectEveryByteFlipDetected(options);
}

void ExpectEveryTruncationDetected(const FrameChunkOptions& options) {
  SCOPED_TRACE("version " + std::to_string(options.version));
  const uint32_t frames = 24, channels = 4;
  const std::string chunk = Encode(MixedChunk(frames), frames, channels, nullptr, options);
  std::vector<float> out;
  for (size_t n = 0; n < chunk.size(); ++n) {
    EXPECT_TRUE(DecodeFrameChunk(std::string_view(chunk).substr(0, n), frames, channels, &out)
                    .IsCorruption())
        << "length " << n;
  }
  std::string longer = chunk + '\0';
  EXPECT_TRUE(DecodeFrameChunk(longer, frames, channels, &out).IsCorruption());
}

TEST(FrameCodecCorruption, EveryTruncationIsDetected) {
  for (const FrameChunkOptions& options : kEveryVersion) ExpectEveryTruncationDetected(options);
}

// Version 2 streams that are well-formed bytes (the checksum holds) but
// impossible for their descriptors or their chunk: each is Corruption.
TEST(FrameCodecCorruption, Version2StreamsMustFitTheirDescriptors) {
  // One decimal channel of 2 frames (order 0): exponents, lengths 2 bytes each.
  const std::string descriptors = {static_cast<char>(ChannelMode::kDecimal), 0};
  const std::string two(2, '\0');
  std::vector<float> out;
  auto decode = [&](const std::vector<std::string>& streams, std::vector<bool> zstd = {}) {
    return DecodeFrameChunk(Version2Around(streams, 2, 1, zstd), 2, 1, &out);
  };
  ASSERT_TRUE(decode({descriptors, two, two, "", "", ""}).ok());  // two zeros
  ASSERT_TRUE(decode({descriptors, two, two, "", "", ""}, {true, true, true}).ok());
  EXPECT_TRUE(decode({descriptors, two + '\0', two, "", "", ""}).IsCorruption());
  EXPECT_TRUE(decode({descriptors, two, "", "", "", ""}).IsCorruption());
  EXPECT_TRUE(decode({descriptors, two, two, "", "abcd", ""}).IsCorruption());
  EXPECT_TRUE(decode({descriptors, two, two, "x", "", ""}).IsCorruption());
  EXPECT_TRUE(decode({descriptors, two, two, "", "", "abcd"}).IsCorruption());
  EXPECT_TRUE(decode({descriptors + '\0', two, two, "", "", ""}).IsCorruption());
  EXPECT_TRUE(decode({"\x07", two, two, "", "", ""}).IsCorruption());  // unknown mode
  EXPECT_TRUE(decode({descriptors, two, two, "", ""}).IsCorruption());  // five streams

  // A declared size beyond what 2 x 1 values can need is refused before
  // anything is allocated.
  std::string huge(1, '\x02');
  PutVarint64(&huge, 2);
  PutVarint64(&huge, 1);
  PutVarint64(&huge, uint64_t{1} << 40);
  huge.push_back(1);  // zstd, of an empty frame
  PutVarint64(&huge, 0);
  for (int i = 0; i < 5; ++i) huge += std::string("\0\0", 2);  // five empty stored streams
  AppendChecksum(&huge);
  EXPECT_TRUE(DecodeFrameChunk(huge, 2, 1, &out).IsCorruption());

  // An unknown stream coding, and a zstd frame of another size than declared.
  const std::string good = Version2Around({descriptors, two, two, "", "", ""}, 2, 1, {true});
  const size_t coding_at = 1 + 1 + 1 + 1;  // version, frames, channels, the size varint
  ASSERT_EQ(good[coding_at], 1);
  for (const auto& [at, byte] : {std::pair<size_t, char>{coding_at, 2}, {coding_at - 1, 3}}) {
    std::string bad = good.substr(0, good.size() - 4);
    bad[at] = byte;
    AppendChecksum(&bad);
    EXPECT_TRUE(DecodeFrameChunk(bad, 2, 1, &out).IsCorruption()) << "byte " << at;
  }
}

// A chunk written by the version 1 encoder (zstd level 19) before version 2
// existed: 24 frames x 5 channels of every mode (decimal "%.4f", and "%g"
// with an escape; constant; raw noise; a channel cycling through -0.0, a NaN
// payload and a denormal). Databases hold such chunks and must keep reading
// them bit for bit.
TEST(FrameCodec, Version1ChunkFromTheVersion1EncoderDecodes) {
  const std::string hex =
      "011805ed0228b52ffd606d00150700f40b01020102006dc57b4102023d040000"
      "10090a0b0b0b0c0b0b140eff0e0b0a0a0806090a0a0a0be2d1d2a0d144397b3d"
      "2ab4b0ecc5b19b17ed683c3339c1b035aa3285e8fa44fe844418abdd67070388"
      "8387d7f8cde11d7be82303a06912e4b004112a0000b1d371d7b153f15f4fd1b3"
      "51f751b3d100798a9e8b86ba899e8a87fa8e998a86ba8f9a86897a8e9b803759"
      "c87bc859c83f48d948fb37d849f84bd9483f3f9ea2e6a26f7ea1e2a662af9eae"
      "00232407000101c0c080ff7fabaaaa3e0f20e0cc7abee1c357869312cb027001"
      "d503c5d819b38e00430044cabcc040e94a9ad8a64b";
  std::string chunk;
  for (size_t i = 0; i + 1 < hex.size(); i += 2) {
    chunk.push_back(static_cast<char>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  }
  const std::vector<uint32_t> bits = {
      0x00000000, 0x42241879, 0x417bc56d, 0x3f800000, 0x80000000,
      0x402bef9e, 0x4225e3a3, 0x417bc56d, 0xa1b779b1, 0x7fc00123,
      0x40ab42c4, 0x4226fb99, 0x417bc56d, 0x03eef362, 0x00000007,
      0x40ff381d, 0x4227695f, 0x417bc56d, 0xe5266d13, 0x80000000,
      0x41289a02, 0x42273852, 0x417bc56d, 0x475de6c4, 0x7fc00123,
      0x41504c98, 0x3eaaaaab, 0x417bc56d, 0x28956075, 0x00000007,
      0x41766b51, 0x42252f4f, 0x417bc56d, 0x8accda26, 0x80000000,
      0x418d5a1d, 0x422375a8, 0x417bc56d, 0x6c0453d7, 0x7fc00123,
      0x419e762b, 0x4221594b, 0x417bc56d, 0xce3bcd88, 0x00000007,
      0x41ae70a4, 0x421eeb85, 0x417bc56d, 0xb0734739, 0x80000000,
      0x41bd346e, 0x421c3dd9, 0x417bc56d, 0x11aac0ea, 0x7fc00123,
      0x41cab1f9, 0x421961e5, 0x417bc56d, 0xf3e23a9b, 0x00000007,
      0x41d6de35, 0x421668a7, 0x417bc56d, 0x5519b44c, 0x80000000,
      0x41e1b333, 0x42136282, 0x417bc56d, 0x37512dfd, 0x7fc00123,
      0x41eb3055, 0x42105ed3, 0x417bc56d, 0x9888a7ae, 0x00000007,
      0x41f35a1d, 0x420d6b6b, 0x417bc56d, 0x7ac0215f, 0x80000000,
      0x41fa398c, 0x420a94ca, 0x417bc56d, 0xdcf79b10, 0x7fc00123,
      0x41ffdc5d, 0x4207e57a, 0x417bc56d, 0xbe2f14c1, 0x00000007,
      0x42022a65, 0x420565fe, 0x417bc56d, 0x20668e72, 0x80000000,
      0x4203dc43, 0x42031cc6, 0x417bc56d, 0x819e0823, 0x7fc00123,
      0x4205107d, 0x42010dd3, 0x417bc56d, 0x63d581d4, 0x00000007,
      0x4205d4fe, 0x41fe75f7, 0x417bc56d, 0xc50cfb85, 0x80000000,
      0x420638ef, 0x41fb4711, 0x417bc56d, 0xa7447536, 0x7fc00123,
      0x42064c30, 0x41f889a0, 0x417bc56d, 0x097beee7, 0x00000007,
  };
  std::vector<float> want;
  for (uint32_t b : bits) want.push_back(FromBits(b));
  std::vector<float> out;
  const Status s = DecodeFrameChunk(chunk, 24, 5, &out);
  ASSERT_TRUE(s.ok()) << s.ToString();
  ExpectSameBits(out, want, 5);
  // Written again as version 1, it is the same bytes: that writer is unchanged.
  EXPECT_EQ(Encode(want, 24, 5, nullptr, {1, 19}), chunk);
}

}  // namespace
}  // namespace motiondb::format
