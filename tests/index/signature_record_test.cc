// The SequenceSignatureRecord (FORMAT.md): a round trip is exact, and the
// decoder refuses a shape holding a value that is not finite.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "engine/core/halves.h"
#include "engine/index/index_records.h"
#include "engine/store/flatbuffer_record.h"
#include "format/keys.h"
#include "index_generated.h"

namespace motiondb::index {
namespace {

constexpr uint64_t kId = 12;

features::SequenceSignature SignatureOf(float value_at_7) {
  features::SequenceSignature s;
  s.shape.resize(features::kSignatureFrames, features::kSignatureDims);
  for (Eigen::Index i = 0; i < s.shape.size(); ++i) s.shape.data()[i] = 0.25f * std::sin(0.3f * float(i));
  s.shape.data()[7] = value_at_7;
  RoundToHalves(s.shape.data(), static_cast<size_t>(s.shape.size()));  // as SignatureOf stores them
  for (size_t l = 0; l < s.leaf_ms.size(); ++l) s.leaf_ms[l] = 0.01f * float(l);
  s.travel = {0.1f, 0.2f, 0.3f, -0.4f, 0.5f, -0.6f};
  s.frames = 9;
  return s;
}

Status RoundTrip(const features::SequenceSignature& in, features::SequenceSignature* out) {
  const std::string key = format::IdKey(kId);
  return DecodeSignature(key, EncodeSignature(kId, in, key), out);
}

TEST(SignatureRecord, RoundTripsExactly) {
  // 65504 is the largest finite half: finite, and kept.
  const features::SequenceSignature in = SignatureOf(65504.0f);
  features::SequenceSignature out;
  ASSERT_TRUE(RoundTrip(in, &out).ok());
  EXPECT_EQ(out.shape, in.shape);  // the values are halves already
  EXPECT_EQ(out.leaf_ms, in.leaf_ms);
  EXPECT_EQ(out.frames, in.frames);
  EXPECT_EQ(out.travel.turn, in.travel.turn);
}

// A record whose shape holds the half `bits` at one place, written below the
// encoder (which never writes one that is not finite).
std::string RecordWithHalf(uint16_t bits) {
  const features::SequenceSignature s = SignatureOf(0.5f);
  std::vector<uint16_t> shape(static_cast<size_t>(s.shape.size()));
  FloatsToHalves(s.shape.data(), shape.size(), shape.data());
  shape[7] = bits;
  flatbuffers::FlatBufferBuilder b;
  const std::vector<float> travel = {0.1f, 0.2f, 0.3f, -0.4f, 0.5f, -0.6f};
  auto signature = fbs::CreateSignatureRecord(b, s.frames, b.CreateVector(shape),
                                             b.CreateVector(s.leaf_ms.data(), s.leaf_ms.size()), b.CreateVector(travel));
  b.Finish(fbs::CreateSequenceSignatureRecord(b, kId, signature));
  return store::SealBuilder(b, format::RecordType::kSignature, format::IdKey(kId));
}

TEST(SignatureRecord, AShapeValueThatIsNotFiniteIsDamage) {
  features::SequenceSignature out;
  ASSERT_TRUE(DecodeSignature(format::IdKey(kId), RecordWithHalf(0x3C00), &out).ok());  // 1.0
  EXPECT_EQ(out.shape.data()[7], 1.0f);
  ASSERT_TRUE(DecodeSignature(format::IdKey(kId), RecordWithHalf(0xFBFF), &out).ok());  // -65504
  // +inf, -inf, NaNs: the exponent's bits all set.
  for (uint16_t bad : {0x7C00, 0xFC00, 0x7E00, 0x7C01, 0xFFFF}) {
    const Status s = DecodeSignature(format::IdKey(kId), RecordWithHalf(bad), &out);
    EXPECT_TRUE(s.IsCorruption()) << std::hex << bad << ": " << s.ToString();
    EXPECT_NE(s.message().find("non-finite shape value"), std::string::npos) << s.ToString();
  }
}

}  // namespace
}  // namespace motiondb::index
