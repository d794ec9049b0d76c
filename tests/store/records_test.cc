// The record decoders (engine/store/records.h) on values at any alignment, as
// LMDB hands them out, and on a FlatBuffer whose [double] the verifier passes
// although its elements are misaligned (a record_fuzz finding).
#include "engine/store/records.h"

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "engine/store/flatbuffer_record.h"
#include "format/keys.h"
#include "records_generated.h"
#include "store/test_motion.h"

namespace motiondb::store {
namespace {

using format::RecordType;

// `value` copied to `offset` bytes past an 8-byte boundary inside *storage.
std::string_view CopyAtOffset(std::string_view value, size_t offset, std::vector<uint64_t>* storage) {
  storage->assign(value.size() / sizeof(uint64_t) + 2, 0);
  char* start = reinterpret_cast<char*>(storage->data()) + offset;
  std::memcpy(start, value.data(), value.size());
  return std::string_view(start, value.size());
}

void ExpectSameSkeleton(const Skeleton& a, const Skeleton& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.angles_in_radians, b.angles_in_radians);
  EXPECT_EQ(a.length_unit, b.length_unit);
  ASSERT_EQ(a.joints.size(), b.joints.size());
  for (size_t j = 0; j < a.joints.size(); ++j) {
    EXPECT_EQ(a.joints[j].name, b.joints[j].name);
    EXPECT_EQ(a.joints[j].parent, b.joints[j].parent);
    EXPECT_EQ(a.joints[j].offset, b.joints[j].offset);
    EXPECT_EQ(a.joints[j].channels, b.joints[j].channels);
    EXPECT_EQ(a.joints[j].axis, b.joints[j].axis);
    EXPECT_EQ(a.joints[j].axis_order, b.joints[j].axis_order);
    EXPECT_EQ(a.joints[j].end_site, b.joints[j].end_site);
  }
}

// Every decoder copies the payload to an aligned buffer before FlatBuffers
// reads it, so a value at an odd address decodes to the same fields.
TEST(StoreRecords, MisalignedValuesDecodeLikeAlignedOnes) {
  Skeleton skeleton = testing::MakeTestMotion(2).skeleton;
  skeleton.name = "test";
  skeleton.joints[1].axis = {10.5, -20.25, 30};  // ASF-style axes: doubles that are not all 0
  skeleton.length_unit = 0.45;
  const std::string skeleton_key = format::IdKey(7);
  const std::string skeleton_value = EncodeSkeleton(7, skeleton, skeleton_key);

  SequenceRow row;
  row.info.id = 3;
  row.info.name = "walk";
  row.info.frame_count = 100;
  row.info.frame_time = 1.0 / 120;
  row.info.joint_count = 21;
  row.chunk_frames = 64;
  row.chunk_count = 2;
  const std::string sequence_key = format::IdKey(3);
  const std::string sequence_value = EncodeSequence(row, sequence_key);

  FrameChunk chunk;
  chunk.sequence_id = 3;
  chunk.chunk_index = 1;
  chunk.first_frame = 64;
  chunk.frame_count = 36;
  chunk.channel_count = 9;
  chunk.data = "codec bytes";
  const std::string chunk_key = format::ChunkKey(3, 1);
  const std::string chunk_value = EncodeFrameChunk(chunk, chunk_key);

  Meta meta;
  meta.chunk_frames = 64;
  meta.next_sequence_id = 4;
  const std::string meta_value = EncodeMeta(meta);
  const std::string ref_value = EncodeIdRef(RecordType::kNameRef, 3, "walk");

  // Offset 1 is the case the fuzzer hit; every other residue mod 8 too.
  for (size_t offset = 0; offset < sizeof(uint64_t); ++offset) {
    SCOPED_TRACE("offset " + std::to_string(offset));
    std::vector<uint64_t> storage;
    uint64_t id = 0;
    Skeleton s;
    ASSERT_TRUE(DecodeSkeleton(skeleton_key, CopyAtOffset(skeleton_value, offset, &storage), &id, &s).ok());
    EXPECT_EQ(id, 7u);
    ExpectSameSkeleton(s, skeleton);

    SequenceRow r;
    ASSERT_TRUE(DecodeSequence(sequence_key, CopyAtOffset(sequence_value, offset, &storage), &r).ok());
    EXPECT_EQ(r.info.name, "walk");
    EXPECT_EQ(r.info.frame_time, row.info.frame_time);
    EXPECT_EQ(r.chunk_count, 2u);

    std::string scratch;
    FrameChunk c;
    ASSERT_TRUE(DecodeFrameChunk(chunk_key, CopyAtOffset(chunk_value, offset, &storage), &scratch, &c).ok());
    EXPECT_EQ(c.first_frame, 64u);
    EXPECT_EQ(c.frame_count, 36u);
    EXPECT_EQ(c.data, "codec bytes");

    Meta m;
    ASSERT_TRUE(DecodeMeta(CopyAtOffset(meta_value, offset, &storage), &m).ok());
    EXPECT_EQ(m.chunk_frames, 64u);
    EXPECT_EQ(m.next_sequence_id, 4u);

    uint64_t ref = 0;
    ASSERT_TRUE(DecodeIdRef(RecordType::kNameRef, "walk", CopyAtOffset(ref_value, offset, &storage), &ref).ok());
    EXPECT_EQ(ref, 3u);
  }
}

// A one-joint skeleton record whose root offset is a [double] laid over a
// [uint] vector of 7 words: the first word (3) reads as the double vector's
// length, the next six as its doubles, which therefore start 4 bytes after a
// 4-aligned word. `shift` puts one more word in front, moving that word to
// the other residue mod 8. *misaligned: whether the doubles ended up 4 bytes
// off an 8-byte boundary (the verifier accepts both).
std::string SkeletonWithOverlaidOffset(const Skeleton& s, std::string_view key, bool shift, bool* misaligned) {
  flatbuffers::FlatBufferBuilder b;
  b.ForceDefaults(true);
  std::vector<uint32_t> words(7);
  words[0] = 3;
  std::memcpy(&words[1], s.joints[0].offset.data(), sizeof s.joints[0].offset);
  if (shift) b.PushElement<uint32_t>(0);
  const auto words_vector = b.CreateVector(words);
  // Builder offsets count from the buffer's end; the first word is 4 bytes
  // past the vector's length prefix.
  const flatbuffers::Offset<flatbuffers::Vector<double>> overlay(words_vector.o - 4);
  const auto name = b.CreateString(s.joints[0].name);
  const auto axis = b.CreateVector(s.joints[0].axis.data(), 3);
  const auto order = b.CreateString(s.joints[0].axis_order);
  const auto joint = fbs::CreateJointRecord(b, name, -1, overlay, 0, axis, order, false, 0);
  const auto joints = b.CreateVector(&joint, 1);
  b.Finish(fbs::CreateSkeletonRecord(b, 1, b.CreateString(s.name), joints, s.angles_in_radians,
                                     s.length_unit, SkeletonHash(s)));
  const size_t doubles_at = b.GetSize() - overlay.o + sizeof(uint32_t);
  *misaligned = doubles_at % alignof(double) != 0;
  return SealBuilder(b, RecordType::kSkeleton, key);
}

// FlatBuffers' verifier checks a vector's length prefix for alignment but not
// its elements, so without ElementsAligned this record read three doubles
// through a misaligned pointer (UBSan: misaligned address in
// flatbuffers/buffer.h). Now it is Corruption; the aligned twin still decodes.
TEST(StoreRecords, MisalignedDoubleVectorIsCorruption) {
  Skeleton s;
  Joint root;
  root.name = "root";
  root.offset = {1.5, -2.25, 3};
  s.joints.push_back(root);
  const std::string key = format::IdKey(1);
  int misaligned_seen = 0, aligned_seen = 0;
  for (bool shift : {false, true}) {
    bool misaligned = false;
    const std::string value = SkeletonWithOverlaidOffset(s, key, shift, &misaligned);
    uint64_t id = 0;
    Skeleton out;
    const Status status = DecodeSkeleton(key, value, &id, &out);
    if (misaligned) {
      ++misaligned_seen;
      EXPECT_TRUE(status.IsCorruption()) << status.ToString();
      EXPECT_EQ(status.message(), "skeleton record: joint 0: offset or axis missing, not 3 values or misaligned");
    } else {
      ++aligned_seen;
      ASSERT_TRUE(status.ok()) << status.ToString();
      ExpectSameSkeleton(out, s);
    }
  }
  EXPECT_EQ(misaligned_seen, 1);
  EXPECT_EQ(aligned_seen, 1);
}

}  // namespace
}  // namespace motiondb::store
