// The index parameters' key/value form (IndexMetaRecord.params, FORMAT.md):
// it round-trips, a key an older index lacks takes the value FORMAT.md gives
// it, and a bad or unknown key is refused rather than guessed.
#include "engine/index/params.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "engine/features/features.h"

namespace motiondb::index {
namespace {

Tags Without(Tags tags, const std::string& key) {
  std::erase_if(tags, [&](const auto& kv) { return kv.first == key; });
  return tags;
}

Tags With(Tags tags, const std::string& key, const std::string& value) {
  for (auto& kv : tags) {
    if (kv.first == key) kv.second = value;
  }
  return tags;
}

TEST(IndexParams, RoundTripThroughTags) {
  IndexParams p = WithPatternAngle(DefaultIndexParams(), 20.0);
  p.qt_exact_limit = 1234;
  IndexParams back;
  ASSERT_TRUE(ParamsFromTags(ParamsToTags(p), &back).ok());
  EXPECT_EQ(back.qt_exact_limit, 1234u);
  EXPECT_EQ(back.max_diameter, p.max_diameter);
  EXPECT_EQ(back.merge_diameter, p.merge_diameter);
  EXPECT_EQ(back.join_distance, p.join_distance);
  EXPECT_EQ(back.segment.neighbors, p.segment.neighbors);
  EXPECT_EQ(ParamsToTags(back), ParamsToTags(p));
  EXPECT_EQ(back.features_version, features::kFeaturesVersion);
}

TEST(IndexParams, AnIndexWithoutAFeaturesVersionIsOfTheFirstAndAsksForARebuild) {
  IndexParams back;
  ASSERT_TRUE(ParamsFromTags(Without(ParamsToTags(DefaultIndexParams()), "features.version"), &back).ok());
  EXPECT_EQ(back.features_version, 1u);
  const Status s = CheckIndexVersion(back);
  EXPECT_TRUE(s.IsNotSupported()) << s.ToString();
  EXPECT_NE(s.message().find("version 1, this motiondb computes version"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("motiondb index build"), std::string::npos) << s.message();
  EXPECT_TRUE(CheckIndexVersion(DefaultIndexParams()).ok());
}

TEST(IndexParams, OneLayoutVersionIsRecordedAndCheckedInOnePlace) {
  IndexParams back;
  ASSERT_TRUE(ParamsFromTags(ParamsToTags(DefaultIndexParams()), &back).ok());
  EXPECT_EQ(back.layout_version, kIndexLayoutVersion);
  EXPECT_TRUE(CheckIndexLayout(back).ok());
  // Written before the key: layout 2 when the features are of version 2 (both predate the key), else the oldest.
  ASSERT_TRUE(ParamsFromTags(Without(ParamsToTags(DefaultIndexParams()), "layout.version"), &back).ok());
  EXPECT_EQ(back.layout_version, 2u);
  ASSERT_TRUE(ParamsFromTags(Without(Without(ParamsToTags(DefaultIndexParams()), "layout.version"), "features.version"),
                             &back)
                  .ok());
  EXPECT_EQ(back.layout_version, 1u);
  const Status s = CheckIndexLayout(back);
  EXPECT_TRUE(s.IsNotSupported()) << s.ToString();
  EXPECT_NE(s.message().find("written in layout 1, this motiondb reads layout"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("motiondb index build"), std::string::npos) << s.message();
  EXPECT_EQ(CheckIndexVersion(back).message(), s.message()) << "the layout is checked first";
}

TEST(IndexParams, NewBuildsRecordTheDefaultLimit) {
  IndexParams back;
  ASSERT_TRUE(ParamsFromTags(ParamsToTags(DefaultIndexParams()), &back).ok());
  EXPECT_EQ(back.qt_exact_limit, kDefaultQtExactLimit);
}

TEST(IndexParams, AnIndexWithoutTheLimitReadsAsFormatMdSays) {
  IndexParams back;
  ASSERT_TRUE(ParamsFromTags(Without(ParamsToTags(DefaultIndexParams()), "qt.exact_limit"), &back).ok());
  EXPECT_EQ(back.qt_exact_limit, 8192u);
  EXPECT_EQ(kUnrecordedQtExactLimit, 8192u);
}

TEST(IndexParams, NewBuildsRecordTheStrideAndAnIndexWithoutItEmbeddedEveryFrame) {
  IndexParams back;
  ASSERT_TRUE(ParamsFromTags(ParamsToTags(DefaultIndexParams()), &back).ok());
  EXPECT_EQ(back.segment.isomap_stride, 2u);
  ASSERT_TRUE(ParamsFromTags(Without(ParamsToTags(DefaultIndexParams()), "segment.isomap_stride"), &back).ok());
  EXPECT_EQ(back.segment.isomap_stride, 1u);
}

TEST(IndexParams, BadValuesAndUnknownKeysAreRefused) {
  const Tags tags = ParamsToTags(DefaultIndexParams());
  IndexParams out;
  for (const char* bad : {"0", "-3", "1.5", "x", "4294967296"}) {
    EXPECT_TRUE(ParamsFromTags(With(tags, "qt.exact_limit", bad), &out).IsCorruption()) << bad;
    EXPECT_TRUE(ParamsFromTags(With(tags, "features.version", bad), &out).IsCorruption()) << bad;
    EXPECT_TRUE(ParamsFromTags(With(tags, "segment.isomap_stride", bad), &out).IsCorruption()) << bad;
  }
  EXPECT_TRUE(ParamsFromTags(With(tags, "segment.isomap_stride", "65"), &out).IsInvalidArgument());
  Tags unknown = tags;
  unknown.emplace_back("qt.future_knob", "1");
  EXPECT_TRUE(ParamsFromTags(unknown, &out).IsNotSupported());
}

}  // namespace
}  // namespace motiondb::index
