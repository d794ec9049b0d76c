// `dump` prints the index's records too: every one, with the fields the
// index's own readers see, and a damaged one as an error line.
#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <tuple>

#include "engine/index/index_records.h"
#include "format/keys.h"
#include "testing/test_env.h"
#include "tests/index/indexed_db.h"

namespace motiondb {
namespace {

using nlohmann::json;

// The dump of the database at `path`, one parsed object per line.
std::vector<json> DumpOf(const std::filesystem::path& path) {
  auto db = testing::Open(path);
  std::vector<json> lines;
  Status s = db->Dump([&](const std::string& l) { lines.push_back(json::parse(l)); });
  EXPECT_TRUE(s.ok()) << s.ToString();
  return lines;
}

std::vector<json> OfTable(const std::vector<json>& lines, const std::string& table) {
  std::vector<json> out;
  for (const json& l : lines)
    if (l.value("table", "") == table) out.push_back(l);
  return out;
}

TEST(DumpIndex, PrintsEveryIndexRecordConsistently) {
  testing::TempDir dir;
  const auto path = dir.path() / "db";
  testing::MakeIndexedDatabase(path, 4);
  const std::vector<json> lines = DumpOf(path);
  for (const json& l : lines) EXPECT_FALSE(l.contains("error")) << l.dump();

  json meta;
  for (const json& l : OfTable(lines, "meta"))
    if (l.value("key", "") == "index") meta = l;
  ASSERT_TRUE(meta.is_object()) << "no index metadata line";
  EXPECT_EQ(meta["pattern_count"].size(), static_cast<size_t>(kNodeCount));

  const std::vector<json> segments = OfTable(lines, "segments");
  ASSERT_EQ(segments.size(), 4u);
  for (const json& s : segments) {
    const json& c = s["coarse"];
    EXPECT_EQ(c["values"].size(), c["frames"].get<size_t>());
    EXPECT_EQ(c["values"][0].size(), static_cast<size_t>(features::NodeDim(Node::kBody)));
  }

  // Patterns: as many per node as the metadata counts, ids 0..count-1.
  std::map<std::string, std::set<uint32_t>> ids;
  for (const json& p : OfTable(lines, "patterns")) ids[p["node"].get<std::string>()].insert(p["id"].get<uint32_t>());
  for (const auto& [node, count] : meta["pattern_count"].items()) {
    ASSERT_EQ(ids[node].size(), count.get<size_t>()) << node;
    if (!ids[node].empty()) {
      EXPECT_EQ(*ids[node].rbegin(), count.get<uint32_t>() - 1) << node;
    }
  }

  // Every symbol of every pattern list is one posting entry, and back.
  const std::vector<json> lists = OfTable(lines, "pattern_lists");
  EXPECT_EQ(lists.size(), 4u * kNodeCount);
  std::multiset<std::tuple<std::string, uint32_t, uint64_t, uint32_t>> from_lists, from_postings;
  for (const json& l : lists)
    for (uint32_t i = 0; i < l["patterns"].size(); ++i)
      from_lists.insert({l["node"].get<std::string>(), l["patterns"][i].get<uint32_t>(),
                         l["sequence"].get<uint64_t>(), i});
  for (const json& p : OfTable(lines, "postings"))
    for (const json& e : p["entries"])
      from_postings.insert({p["node"].get<std::string>(), p["pattern"].get<uint32_t>(), e[0].get<uint64_t>(),
                            e[1].get<uint32_t>()});
  EXPECT_FALSE(from_lists.empty());
  EXPECT_EQ(from_lists, from_postings);
}

TEST(DumpIndex, ReportsADamagedIndexRecordAndGoesOn) {
  testing::TempDir dir;
  const auto path = dir.path() / "db";
  testing::MakeIndexedDatabase(path, 2);
  const size_t clean = DumpOf(path).size();
  testing::Tamper(path, [](store::WriteTxn& txn) {
    return txn.Put(store::Table::kPatterns, format::PatternKey(0, 0), "not a pattern record");
  });
  const std::vector<json> lines = DumpOf(path);
  EXPECT_EQ(lines.size(), clean);
  size_t errors = 0;
  for (const json& l : lines)
    if (l.contains("error")) {
      ++errors;
      EXPECT_EQ(l["table"], "patterns");
      EXPECT_EQ(l["key_hex"], format::HexBytes(format::PatternKey(0, 0)));
    }
  EXPECT_EQ(errors, 1u);
  EXPECT_EQ(lines.back()["table"], "postings");
}

TEST(DumpIndex, ADatabaseWithoutAnIndexDumpsNoIndexRecords) {
  testing::TempDir dir;
  const auto path = dir.path() / "db";
  {
    auto db = testing::Open(path);
    testing::IngestRange(*db, 0, 2);
  }
  for (const json& l : DumpOf(path)) {
    EXPECT_NE(l.value("key", ""), "index");
    EXPECT_EQ(l.value("table", "frames").find("pattern"), std::string::npos) << l.dump();
  }
}

}  // namespace
}  // namespace motiondb
