// The SummaryBlockRecord (FORMAT.md): a round trip is exact, and the decoder
// refuses a block whose rows do not fit it, whatever field is broken.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "engine/index/index_records.h"
#include "engine/store/flatbuffer_record.h"
#include "format/keys.h"
#include "index_generated.h"

namespace motiondb::index {
namespace {

constexpr uint64_t kBlock = 3;

SummaryRow RowOf(uint64_t id) {
  SummaryRow row;
  row.sequence_id = id;
  row.source_frames = 100 + static_cast<uint32_t>(id);
  features::SignatureSummary& s = row.summary;
  for (size_t v = 0; v < s.leaf_pyramid.size(); ++v) s.leaf_pyramid[v] = std::sin(0.37f * float(v) + float(id));
  for (size_t l = 0; l < s.leaf_ms.size(); ++l) s.leaf_ms[l] = 0.01f * float(l + id);
  s.travel = {0.1f, 0.2f, 0.3f, -0.4f, 0.5f, -0.6f};
  s.frames = 7 + static_cast<uint32_t>(id % 5);
  return row;
}

SummaryBlock BlockOf(std::initializer_list<uint64_t> ids) {
  SummaryBlock b;
  b.block = kBlock;
  for (uint64_t id : ids) b.rows.push_back(RowOf(id));
  return b;
}

Status Decode(const std::string& value, SummaryBlock* out = nullptr) {
  SummaryBlock ignored;
  return DecodeSummaryBlock(format::IdKey(kBlock), value, out ? out : &ignored);
}

std::string Encode(const SummaryBlock& b) { return EncodeSummaryBlock(b, format::IdKey(kBlock)); }

TEST(SummaryBlockRecord, RoundTripIsExact) {
  const uint64_t first = kBlock * kSummaryBlockIds;
  const SummaryBlock b = BlockOf({first, first + 5, first + kSummaryBlockIds - 1});
  SummaryBlock back;
  ASSERT_TRUE(Decode(Encode(b), &back).ok());
  EXPECT_EQ(back.block, kBlock);
  ASSERT_EQ(back.rows.size(), b.rows.size());
  for (size_t i = 0; i < b.rows.size(); ++i) {
    const SummaryRow &x = b.rows[i], &y = back.rows[i];
    EXPECT_EQ(x.sequence_id, y.sequence_id);
    EXPECT_EQ(x.source_frames, y.source_frames);
    EXPECT_EQ(x.summary.frames, y.summary.frames);
    EXPECT_EQ(x.summary.leaf_pyramid, y.summary.leaf_pyramid);
    EXPECT_EQ(x.summary.leaf_ms, y.summary.leaf_ms);
    EXPECT_EQ(std::memcmp(&x.summary.travel, &y.summary.travel, sizeof x.summary.travel), 0);
  }
}

TEST(SummaryBlockRecord, RefusesRowsThatDoNotFitTheBlock) {
  const uint64_t first = kBlock * kSummaryBlockIds;
  auto refused = [](const SummaryBlock& b, const char* why) {
    const Status s = Decode(Encode(b));
    EXPECT_TRUE(s.IsCorruption()) << why << ": " << s.ToString();
    EXPECT_NE(s.message().find("summary block record"), std::string::npos) << s.message();
  };
  refused(BlockOf({}), "no rows");
  refused(BlockOf({first - 1}), "an id of the block before");
  refused(BlockOf({first + kSummaryBlockIds}), "an id of the block after");
  refused(BlockOf({first + 2, first + 1}), "descending ids");
  refused(BlockOf({first + 2, first + 2}), "a repeated id");
  SummaryBlock b = BlockOf({first});
  b.rows[0].summary.frames = 0;
  refused(b, "no frames");
  b = BlockOf({first});
  b.rows[0].summary.leaf_ms[3] = -1;
  refused(b, "negative movement");
  b = BlockOf({first});
  b.rows[0].summary.leaf_pyramid[100] = std::numeric_limits<float>::infinity();
  refused(b, "an infinite shape mean");
  b = BlockOf({first});
  b.rows[0].summary.travel.turn = std::numeric_limits<float>::quiet_NaN();
  refused(b, "a NaN travel value");
  // Stored under another block's key.
  b = BlockOf({first});
  const Status other = DecodeSummaryBlock(format::IdKey(kBlock + 1), EncodeSummaryBlock(b, format::IdKey(kBlock + 1)),
                                          &b);
  EXPECT_TRUE(other.IsCorruption()) << other.ToString();
}

TEST(SummaryBlockRecord, AppendAddsTheRowsAfterOthersOrLeavesThemAsTheyWere) {
  const uint64_t first = kBlock * kSummaryBlockIds;
  std::vector<SummaryRow> rows = {RowOf(first - 7)};
  const SummaryBlock stored = BlockOf({first, first + 3});
  ASSERT_TRUE(AppendSummaryRows(format::IdKey(kBlock), Encode(stored), &rows).ok());
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].sequence_id, first - 7);
  EXPECT_EQ(rows[2].sequence_id, first + 3);
  EXPECT_EQ(rows[2].summary.leaf_pyramid, stored.rows[1].summary.leaf_pyramid);
  // A damaged row past good ones: none of the block's rows stay.
  SummaryBlock b = BlockOf({first + 4, first + 5, first + 6});
  b.rows[2].summary.leaf_ms[0] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_TRUE(AppendSummaryRows(format::IdKey(kBlock), Encode(b), &rows).IsCorruption());
  EXPECT_EQ(rows.size(), 3u);
}

TEST(SummaryBlockRecord, RefusesVectorsOfAnotherLength) {
  const uint64_t id = kBlock * kSummaryBlockIds;
  const SummaryRow row = RowOf(id);
  const std::vector<float> pyramid(row.summary.leaf_pyramid.begin(), row.summary.leaf_pyramid.end());
  const std::vector<float> leaf_ms(row.summary.leaf_ms.begin(), row.summary.leaf_ms.end());
  const std::vector<float> travel(6, 0.f);
  // Each vector in turn one value short.
  for (int broken = 0; broken < 5; ++broken) {
    flatbuffers::FlatBufferBuilder b;
    auto shorter = [&](const auto& v, int which) {
      auto copy = v;
      if (which == broken) copy.pop_back();
      return b.CreateVector(copy);
    };
    const std::vector<uint32_t> source_frames = {row.source_frames}, frames = {row.summary.frames};
    const std::vector<uint64_t> ids = {id};
    auto ids_v = b.CreateVector(ids);
    auto sf = shorter(source_frames, 0);
    auto fr = shorter(frames, 1);
    auto py = shorter(pyramid, 2);
    auto ms = shorter(leaf_ms, 3);
    auto tr = shorter(travel, 4);
    b.Finish(fbs::CreateSummaryBlockRecord(b, kBlock, ids_v, sf, fr, py, ms, tr));
    const Status s = Decode(store::SealBuilder(b, format::RecordType::kSummaryBlock, format::IdKey(kBlock)));
    EXPECT_TRUE(s.IsCorruption()) << "vector " << broken << ": " << s.ToString();
    EXPECT_NE(s.message().find("value count"), std::string::npos) << s.message();
  }
}

}  // namespace
}  // namespace motiondb::index
