// The SequenceIndexRecord and its coarse features (FORMAT.md): a round trip is
// exact, a record written before coarse features decodes without them, and the
// decoder refuses coarse features that do not fit the record.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "engine/index/index_records.h"
#include "engine/store/flatbuffer_record.h"
#include "format/keys.h"
#include "index_generated.h"

namespace motiondb::index {
namespace {

constexpr uint64_t kId = 7;

SequenceIndex WithCoarse(uint32_t analysis_frames) {
  SequenceIndex si;
  si.sequence_id = kId;
  for (int i = 0; i < body::kLandmarkCount; ++i) si.landmarks[i] = i % 5 == 4 ? -1 : 2 * i;
  si.analysis_frames = analysis_frames;
  features::SequenceFeatures f;
  f.frames = analysis_frames;
  f.source_fps = 120;
  f.source_frames = 4 * analysis_frames;
  for (size_t l = 0; l < f.leaf.size(); ++l) {
    f.leaf[l].resize(f.frames, features::kLeafDims[l]);
    for (Eigen::Index r = 0; r < f.leaf[l].rows(); ++r)
      for (Eigen::Index c = 0; c < f.leaf[l].cols(); ++c) f.leaf[l](r, c) = std::cos(0.3f * float(r) + float(c * 7 + l));
  }
  si.has_coarse = true;
  si.coarse = features::Coarsen(f);
  return si;
}

// A record whose coarse table is written field by field, to break one of them.
std::string RecordWith(uint32_t analysis_frames, double fps, uint32_t frames, double source_fps,
                       const std::vector<float>& values) {
  flatbuffers::FlatBufferBuilder b;
  std::vector<uint16_t> halves;
  for (float x : values) halves.push_back(Eigen::numext::bit_cast<uint16_t>(Eigen::half(x)));
  auto v = b.CreateVector(halves);
  auto coarse = fbs::CreateCoarseFeaturesRecord(b, fps, frames, source_fps, 100, v);
  std::vector<int> landmarks(body::kLandmarkCount, -1);
  auto lm = b.CreateVector(landmarks);
  b.Finish(fbs::CreateSequenceIndexRecord(b, kId, lm, analysis_frames, coarse));
  return store::SealBuilder(b, format::RecordType::kSegments, format::IdKey(kId));
}

Status Decode(const std::string& value) {
  SequenceIndex si;
  return DecodeSequenceIndex(format::IdKey(kId), value, &si);
}

TEST(SequenceIndexRecord, RoundTripIsExact) {
  for (uint32_t frames : {0u, 1u, 2u, 3u, 100u}) {
    const SequenceIndex si = WithCoarse(frames);
    const std::string key = format::IdKey(kId);
    SequenceIndex back;
    ASSERT_TRUE(DecodeSequenceIndex(key, EncodeSequenceIndex(si, key), &back).ok()) << frames;
    EXPECT_EQ(back.landmarks, si.landmarks);
    EXPECT_EQ(back.analysis_frames, frames);
    ASSERT_TRUE(back.has_coarse);
    EXPECT_EQ(back.coarse.frames, (frames + 2) / 3);
    EXPECT_EQ(back.coarse.fps, si.coarse.fps);
    EXPECT_EQ(back.coarse.source_fps, 120.0);
    EXPECT_EQ(back.coarse.source_frames, 4 * frames);
    for (size_t l = 0; l < si.coarse.leaf.size(); ++l) EXPECT_EQ(back.coarse.leaf[l], si.coarse.leaf[l]);
  }
}

// Coarse features are stored in half precision, which Coarsen already rounds
// to, saturating: a glitch of a huge value stays finite, and the record valid.
// A stretch read on its own gives the signature of the same frames of the
// whole (what a query's window of a long hit relies on), and a stretch
// outside the whole is refused.
TEST(SequenceIndexRecord, AStretchHasTheSignatureOfThoseFramesOfTheWhole) {
  const SequenceIndex si = WithCoarse(200);
  const std::string key = format::IdKey(kId);
  const std::string value = EncodeSequenceIndex(si, key);
  SequenceIndex whole;
  ASSERT_TRUE(DecodeSequenceIndex(key, value, &whole).ok());
  CoarseStretches stretches;
  ASSERT_TRUE(stretches.Open(key, value).ok());
  const uint32_t frames = whole.coarse.frames;
  ASSERT_EQ(stretches.whole().frames, frames);
  ASSERT_GT(frames, 10u);
  for (auto [b, e] : {std::pair<uint32_t, uint32_t>{0, frames}, {0, 1}, {3, 9}, {frames - 4, frames}, {5, 6}}) {
    features::SequenceFeatures stretch;
    ASSERT_TRUE(stretches.Stretch(b, e, &stretch).ok()) << b << " " << e;
    EXPECT_EQ(stretch.frames, e - b);
    const features::SequenceSignature want = features::SignatureOf(whole.coarse, b, e);
    const features::SequenceSignature got = features::SignatureOf(stretch, 0, e - b);
    EXPECT_EQ(got.shape, want.shape) << b << " " << e;
    EXPECT_EQ(got.leaf_ms, want.leaf_ms) << b << " " << e;
    EXPECT_EQ(got.frames, want.frames);
    EXPECT_EQ(std::memcmp(&got.travel, &want.travel, sizeof got.travel), 0) << b << " " << e;
  }
  features::SequenceFeatures stretch;
  EXPECT_TRUE(stretches.Stretch(4, 4, &stretch).IsInvalidArgument());
  EXPECT_TRUE(stretches.Stretch(0, frames + 1, &stretch).IsInvalidArgument());
}

TEST(SequenceIndexRecord, CoarseValuesAreHalvesAndSaturate) {
  EXPECT_EQ(features::RoundToHalf(0.5f), 0.5f);
  EXPECT_EQ(features::RoundToHalf(1e9f), 65504.0f);
  EXPECT_EQ(features::RoundToHalf(-1e9f), -65504.0f);
  EXPECT_NEAR(features::RoundToHalf(0.1234567f), 0.1234567f, 1e-4f);
  SequenceIndex si = WithCoarse(3);
  si.coarse.leaf[1](0, 6) = 1e9f;  // as if Coarsen had not rounded it
  const std::string key = format::IdKey(kId);
  SequenceIndex back;
  ASSERT_TRUE(DecodeSequenceIndex(key, EncodeSequenceIndex(si, key), &back).ok());
  EXPECT_EQ(back.coarse.leaf[1](0, 6), 65504.0f);
}

TEST(SequenceIndexRecord, RecordWithoutCoarseFeaturesDecodesWithout) {
  SequenceIndex si = WithCoarse(10);
  si.has_coarse = false;  // as indexes before coarse features wrote it
  const std::string key = format::IdKey(kId);
  SequenceIndex back;
  ASSERT_TRUE(DecodeSequenceIndex(key, EncodeSequenceIndex(si, key), &back).ok());
  EXPECT_FALSE(back.has_coarse);
  EXPECT_EQ(back.analysis_frames, 10u);
}

TEST(SequenceIndexRecord, RefusesCoarseFeaturesThatDoNotFit) {
  const std::vector<float> two_frames(2 * 59, 0.5f);
  ASSERT_TRUE(Decode(RecordWith(6, 10.0, 2, 30.0, two_frames)).ok());
  std::vector<float> bad = two_frames;
  bad[61] = std::numeric_limits<float>::quiet_NaN();
  for (const auto& [what, value] : std::vector<std::pair<std::string, std::string>>{
           {"another rate", RecordWith(6, 15.0, 2, 30.0, two_frames)},
           {"too few frames for the analysis frames", RecordWith(7, 10.0, 2, 30.0, two_frames)},
           {"frames the values do not hold", RecordWith(9, 10.0, 3, 30.0, two_frames)},
           {"a value short", RecordWith(6, 10.0, 2, 30.0, std::vector<float>(2 * 59 - 1, 0.5f))},
           {"a NaN", RecordWith(6, 10.0, 2, 30.0, bad)},
           {"no source rate", RecordWith(6, 10.0, 2, 0.0, two_frames)},
           {"an infinite source rate", RecordWith(6, 10.0, 2, INFINITY, two_frames)}}) {
    const Status s = Decode(value);
    EXPECT_TRUE(s.IsCorruption()) << what << ": " << s.ToString();
    EXPECT_NE(s.message().find("coarse features"), std::string::npos) << what << ": " << s.message();
  }
}

}  // namespace
}  // namespace motiondb::index
