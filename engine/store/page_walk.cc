#include "engine/store/page_walk.h"

#include <algorithm>
#include <optional>

namespace motiondb::store {

namespace {

using namespace lmdb;

// Who holds a page, for the "used twice" finding.
enum Owner : uint16_t { kNobody = 0, kMetaOwner = 1, kFreeOwner = 2, kFreeListOwner = 3, kFirstTree = 4 };

class Walker {
 public:
  Walker(std::span<const uint8_t> file, const MetaPage& meta, const PageWalkOptions& options, PageWalkReport* report)
      : file_(file), meta_(meta), options_(options), report_(report), page_size_(meta.page_size()) {
    // Pages past the end of the file cannot be read, so they need no owner.
    const uint64_t file_pages = file.size() / page_size_;
    owners_.assign(static_cast<size_t>(std::min(meta.last_page + 1, file_pages)), kNobody);
    checked_.assign(owners_.size(), false);
    for (uint64_t p = 0; p < std::min<uint64_t>(kMetaPages, owners_.size()); ++p) owners_[p] = kMetaOwner;
  }

  void Run() {
    tree_names_ = {"meta pages", "free-page tree", "free list", "main tree"};
    const bool full = options_.tables;
    if (full && options_.free_pages) Walk(kFreeOwner, meta_.free_db, Kind::kFree);
    Walk(kFirstTree, meta_.main_db, Kind::kMain);
    for (size_t t = 0; t < tables_.size(); ++t) {
      const uint16_t owner = static_cast<uint16_t>(kFirstTree + 1 + t);
      tree_names_.push_back("table '" + tables_[t].first + "'");
      if (full) Walk(owner, tables_[t].second, Kind::kTable, tables_[t].first);
      else CheckRootOnly(owner, tables_[t].second);
    }
    for (const auto& t : tables_) report_->tables.push_back(t.first);
    if (full && options_.free_pages) Account();
    report_->used.resize(owners_.size());
    report_->checked = checked_;
    for (size_t p = 0; p < owners_.size(); ++p) report_->used[p] = owners_[p] != kNobody && owners_[p] != kFreeListOwner;
  }

 private:
  enum class Kind { kFree, kMain, kTable };

  struct Counts {
    uint64_t branch = 0, leaf = 0, overflow = 0, entries = 0;
  };

  struct Tree {
    uint16_t owner;
    const DbRecord* db;
    Kind kind;
    std::string_view table;
    Counts counts;
  };

  void Problem(std::string line) {
    ++report_->problem_count;
    if (report_->problems.size() < PageWalkReport::kMaxProblems) report_->problems.push_back(std::move(line));
  }

  std::string Where(uint64_t pgno, uint16_t owner) const {
    return "page " + std::to_string(pgno) + " (" + tree_names_[owner - kMetaOwner] + ")";
  }

  // The bytes of page `pgno`, or empty (with a finding) when it is outside the
  // snapshot or the file.
  std::span<const uint8_t> PageBytes(uint64_t pgno, uint64_t count, uint16_t owner, const char* what) {
    if (pgno < kMetaPages || pgno > meta_.last_page || count > meta_.last_page - pgno + 1) {
      Problem(tree_names_[owner - kMetaOwner] + ": " + what + " " + std::to_string(pgno) +
              (count > 1 ? " (" + std::to_string(count) + " pages)" : std::string()) +
              " is outside the database's pages 2.." + std::to_string(meta_.last_page));
      return {};
    }
    if ((pgno + count) * page_size_ > file_.size()) {
      Problem(Where(pgno, owner) + ": past the end of the file (" + std::to_string(file_.size()) +
              " bytes): the file is truncated");
      return {};
    }
    return file_.subspan(pgno * page_size_, count * page_size_);
  }

  // Claims pages [pgno, pgno + count) for `owner`; false if one already had an owner.
  bool Claim(uint64_t pgno, uint64_t count, uint16_t owner) {
    bool clean = true;
    for (uint64_t p = pgno; p < pgno + count && p < owners_.size(); ++p) {
      if (owners_[p] != kNobody) {
        Problem(Where(p, owner) + ": also used by " + tree_names_[owners_[p] - kMetaOwner]);
        clean = false;
        continue;
      }
      owners_[p] = owner;
    }
    return clean;
  }

  void Walk(uint16_t owner, const DbRecord& db, Kind kind, std::string_view table = {}) {
    if (db.root == kInvalidPage) return;
    Tree tree{owner, &db, kind, table, {}};
    const uint64_t problems_before = report_->problem_count;
    WalkPage(tree, db.root, 1, std::nullopt, std::nullopt);
    if (report_->problem_count != problems_before) return;  // the counts would only repeat the finding
    const std::string name = tree_names_[owner - kMetaOwner];
    auto expect = [&](const char* what, uint64_t found, uint64_t recorded) {
      if (found != recorded)
        Problem(name + ": " + std::to_string(found) + " " + what + " found, the tree records " + std::to_string(recorded));
    };
    expect("entries", tree.counts.entries, db.entries);
    expect("branch pages", tree.counts.branch, db.branch_pages);
    expect("leaf pages", tree.counts.leaf, db.leaf_pages);
    expect("overflow pages", tree.counts.overflow, db.overflow_pages);
  }

  // A page's header: its number, its kind at this depth, its bounds.
  std::optional<std::string> HeaderProblem(const PageHeader& h, uint64_t pgno, bool branch) const {
    if (h.pgno != pgno) return "holds the number of page " + std::to_string(h.pgno);
    const uint16_t want = branch ? kBranch : kLeaf;
    if (h.flags != want)
      return std::string("is not a ") + (branch ? "branch" : "leaf") + " page (flags " + std::to_string(h.flags) + ")";
    if (h.lower < kPageHeaderSize || (h.lower - kPageHeaderSize) % 2 || h.lower > h.upper || h.upper > page_size_)
      return "has bounds " + std::to_string(h.lower) + ".." + std::to_string(h.upper) + " in a page of " +
             std::to_string(page_size_);
    if (h.keys() == 0) return "holds no keys";
    return std::nullopt;
  }

  void CheckRootOnly(uint16_t owner, const DbRecord& db) {
    if (db.root == kInvalidPage) return;
    auto page = PageBytes(db.root, 1, owner, "root page");
    if (page.empty()) return;
    if (auto p = HeaderProblem(ReadPageHeader(page), db.root, db.depth > 1)) Problem(Where(db.root, owner) + ": " + *p);
  }

  void CountPage() {
    ++report_->pages_walked;
    if (options_.release && options_.release_every > 0 && report_->pages_walked % options_.release_every == 0)
      options_.release();
  }

  void WalkPage(Tree& tree, uint64_t pgno, int depth, std::optional<std::string_view> lo,
                std::optional<std::string_view> hi) {
    auto page = PageBytes(pgno, 1, tree.owner, depth == 1 ? "root page" : "child page");
    if (page.empty() || !Claim(pgno, 1, tree.owner)) return;
    CountPage();
    checked_[pgno] = true;
    const bool branch = depth < tree.db->depth;
    const PageHeader h = ReadPageHeader(page);
    if (auto p = HeaderProblem(h, pgno, branch)) return Problem(Where(pgno, tree.owner) + ": " + *p);
    ++(branch ? tree.counts.branch : tree.counts.leaf);
    const bool integer_keys = tree.kind == Kind::kFree;
    std::vector<Node> nodes(h.keys());
    for (size_t i = 0; i < nodes.size(); ++i) {
      if (auto p = ReadNode(page, h, i, branch, &nodes[i])) return Problem(Where(pgno, tree.owner) + ": " + *p);
      if (branch && i == 0) continue;  // a branch page's first key is never compared
      const std::string_view key = nodes[i].key;
      if (key.size() > kMaxKeySize)
        return Problem(Where(pgno, tree.owner) + ": key " + std::to_string(i) + " of " + std::to_string(key.size()) +
                       " bytes");
      const bool after_previous = i == 0 || (branch && i == 1) || CompareKeys(nodes[i - 1].key, key, integer_keys) < 0;
      if (!after_previous || (lo && CompareKeys(key, *lo, integer_keys) < 0) ||
          (hi && CompareKeys(key, *hi, integer_keys) >= 0))
        return Problem(Where(pgno, tree.owner) + ": key " + std::to_string(i) + " is out of order");
    }
    for (size_t i = 0; i < nodes.size(); ++i) {
      if (branch) {
        const auto child_lo = i == 0 ? lo : std::optional<std::string_view>(nodes[i].key);
        const auto child_hi = i + 1 < nodes.size() ? std::optional<std::string_view>(nodes[i + 1].key) : hi;
        WalkPage(tree, nodes[i].child, depth + 1, child_lo, child_hi);
      } else {
        Leaf(tree, pgno, nodes[i]);
      }
    }
  }

  void Leaf(Tree& tree, uint64_t pgno, const Node& node) {
    ++tree.counts.entries;
    const std::string where = Where(pgno, tree.owner);
    if (node.flags & kDupData) return Problem(where + ": a duplicate-key node in a tree without duplicates");
    std::string_view value = node.data;
    if (node.flags & kBigData) {
      const uint64_t run = OverflowPages(node.data_size, page_size_);
      auto bytes = PageBytes(node.overflow_page, run, tree.owner, "overflow page");
      if (bytes.empty() || !Claim(node.overflow_page, run, tree.owner)) return;
      CountPage();
      checked_[node.overflow_page] = true;
      tree.counts.overflow += run;
      const PageHeader h = ReadPageHeader(bytes);
      if (h.pgno != node.overflow_page || h.flags != kOverflow || h.overflow_pages != run)
        return Problem(Where(node.overflow_page, tree.owner) + ": not the overflow run of " +
                       std::to_string(run) + " pages its value needs");
      value = std::string_view(reinterpret_cast<const char*>(bytes.data()) + kPageHeaderSize, node.data_size);
    }
    switch (tree.kind) {
      case Kind::kFree: return FreeList(where, node.key, value);
      case Kind::kMain: return TableRecord(where, node, value);
      case Kind::kTable:
        if (node.flags & kSubData) return Problem(where + ": a sub-table inside table '" + std::string(tree.table) + "'");
        if (options_.on_record) options_.on_record(tree.table, node.key, value);
        return;
    }
  }

  // A free-tree value: u64 count, then that many page numbers, descending.
  void FreeList(const std::string& where, std::string_view key, std::string_view value) {
    const uint64_t count = Load<uint64_t>(std::span(reinterpret_cast<const uint8_t*>(value.data()), value.size()), 0);
    if (key.size() != sizeof(uint64_t) || value.size() % 8 || count != value.size() / 8 - 1)
      return Problem(where + ": a free-page list of " + std::to_string(value.size()) + " bytes claims " +
                     std::to_string(count) + " pages");
    uint64_t previous = kInvalidPage;
    for (uint64_t i = 1; i <= count; ++i) {
      uint64_t p;
      std::memcpy(&p, value.data() + 8 * i, 8);
      if (p >= previous || p < kMetaPages || p > meta_.last_page)
        return Problem(where + ": free page " + std::to_string(p) + " is out of order or range");
      previous = p;
      Claim(p, 1, kFreeListOwner);
    }
  }

  // A main-tree value: a named table's MDB_db.
  void TableRecord(const std::string& where, const Node& node, std::string_view value) {
    const std::string name(node.key);
    // A plain value in the main tree is not damage: LMDB allows it, and
    // motiondb never writes one (such a file is not a motiondb database).
    if (!(node.flags & kSubData)) return void(++report_->main_tree_values);
    if (value.size() != kDbRecordSize) return Problem(where + ": table '" + name + "' has a record of " +
                                                      std::to_string(value.size()) + " bytes");
    const DbRecord db = ReadDbRecord(std::span(reinterpret_cast<const uint8_t*>(value.data()), value.size()));
    if (db.flags & kDupSort) return Problem("table '" + name + "' records flags LMDB tables of motiondb never have");
    if (db.root != kInvalidPage && (db.depth < 1 || db.depth > kMaxDepth))
      return Problem("table '" + name + "' records depth " + std::to_string(db.depth));
    if (db.root == kInvalidPage && db.entries) return Problem("table '" + name + "' is empty but records entries");
    tables_.emplace_back(name, db);
  }

  void Account() {
    if (report_->problem_count) return;  // a skipped subtree's pages would read as lost
    uint64_t lost = 0;
    std::string first;
    for (uint64_t p = kMetaPages; p < owners_.size(); ++p) {
      if (owners_[p] != kNobody) continue;
      if (lost++ < 8) first += (first.empty() ? "" : ", ") + std::to_string(p);
    }
    if (lost)
      Problem(std::to_string(lost) + " pages are neither in use nor free (" + first + (lost > 8 ? ", ..." : "") + ")");
  }

  std::span<const uint8_t> file_;
  const MetaPage& meta_;
  const PageWalkOptions& options_;
  PageWalkReport* report_;
  const uint32_t page_size_;
  std::vector<uint16_t> owners_;
  std::vector<bool> checked_;
  std::vector<std::string> tree_names_;
  std::vector<std::pair<std::string, DbRecord>> tables_;
};

}  // namespace

void WalkPages(std::span<const uint8_t> file, const lmdb::MetaPage& meta, const PageWalkOptions& options,
               PageWalkReport* report) {
  *report = PageWalkReport();
  Walker(file, meta, options, report).Run();
}

}  // namespace motiondb::store
