#include "engine/store/lmdb_format.h"

#include <algorithm>
#include <bit>

namespace motiondb::store::lmdb {

namespace {

// Beyond any map a 64-bit process can hold (x86-64 user space is 2^47 bytes):
// a larger recorded map size is damage, not a real database.
constexpr uint64_t kMaxMapSize = uint64_t{1} << 47;

std::string Hex(uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "0x%llx", static_cast<unsigned long long>(v));
  return buf;
}

std::optional<std::string> TreeProblem(const DbRecord& db, uint64_t last_page, const char* name) {
  if (db.root == kInvalidPage) {
    if (db.entries || db.depth || db.branch_pages || db.leaf_pages || db.overflow_pages)
      return std::string(name) + " tree is empty but records " + std::to_string(db.entries) + " entries";
    return std::nullopt;
  }
  if (db.root < kMetaPages || db.root > last_page)
    return std::string(name) + " tree's root page " + std::to_string(db.root) + " is outside pages 2.." +
           std::to_string(last_page);
  if (db.depth < 1 || db.depth > kMaxDepth)
    return std::string(name) + " tree has depth " + std::to_string(db.depth);
  return std::nullopt;
}

}  // namespace

DbRecord ReadDbRecord(std::span<const uint8_t> b) {
  DbRecord d;
  d.pad = Load<uint32_t>(b, 0);
  d.flags = Load<uint16_t>(b, 4);
  d.depth = Load<uint16_t>(b, 6);
  d.branch_pages = Load<uint64_t>(b, 8);
  d.leaf_pages = Load<uint64_t>(b, 16);
  d.overflow_pages = Load<uint64_t>(b, 24);
  d.entries = Load<uint64_t>(b, 32);
  d.root = Load<uint64_t>(b, 40);
  return d;
}

MetaPage ReadMetaPage(std::span<const uint8_t> page) {
  MetaPage m;
  const PageHeader h = ReadPageHeader(page);
  m.pgno = h.pgno;
  m.flags = h.flags;
  const auto body = page.subspan(std::min(page.size(), kPageHeaderSize));
  m.magic = Load<uint32_t>(body, 0);
  m.version = Load<uint32_t>(body, 4);
  m.mapsize = Load<uint64_t>(body, 16);
  m.free_db = ReadDbRecord(body.subspan(std::min(body.size(), size_t{24})));
  m.main_db = ReadDbRecord(body.subspan(std::min(body.size(), size_t{72})));
  m.last_page = Load<uint64_t>(body, 120);
  m.txnid = Load<uint64_t>(body, 128);
  return m;
}

std::optional<std::string> MetaPageProblem(const MetaPage& m, uint64_t index) {
  if (m.flags != kMetaPage) return "not a meta page (page flags " + Hex(m.flags) + ")";
  if (m.pgno != index) return "holds the number of page " + std::to_string(m.pgno);
  if (m.magic != kMagic) return "bad magic " + Hex(m.magic) + " (an LMDB meta page has " + Hex(kMagic) + ")";
  if (m.version != kDataVersion)
    return "LMDB data format " + std::to_string(m.version) + " (this liblmdb reads " + std::to_string(kDataVersion) +
           ")";
  const uint32_t ps = m.page_size();
  if (ps < kMinPageSize || ps > kMaxPageSize || !std::has_single_bit(ps))
    return "page size " + std::to_string(ps) + " is not a power of two in 512..32768";
  return std::nullopt;
}

std::optional<std::string> MetaProblem(const MetaPage& m, uint64_t index) {
  if (auto p = MetaPageProblem(m, index)) return p;
  const uint32_t ps = m.page_size();
  if (m.last_page < kMetaPages - 1 || m.last_page > kMaxMapSize / ps)
    return "last page " + std::to_string(m.last_page) + " is impossible";
  if (m.mapsize > kMaxMapSize || m.mapsize < (m.last_page + 1) * ps)
    return "map size " + std::to_string(m.mapsize) + " does not hold its " + std::to_string(m.last_page + 1) +
           " pages";
  if (!(m.free_db.flags & kIntegerKey)) return "free-page tree lacks its integer keys (flags " + Hex(m.free_db.flags) + ")";
  if (auto p = TreeProblem(m.free_db, m.last_page, "free-page")) return p;
  if (auto p = TreeProblem(m.main_db, m.last_page, "main")) return p;
  return std::nullopt;
}

PageHeader ReadPageHeader(std::span<const uint8_t> page) {
  PageHeader h;
  h.pgno = Load<uint64_t>(page, 0);
  h.flags = Load<uint16_t>(page, 10);
  h.lower = Load<uint16_t>(page, 12);
  h.upper = Load<uint16_t>(page, 14);
  h.overflow_pages = Load<uint32_t>(page, 12);
  return h;
}

std::optional<std::string> ReadNode(std::span<const uint8_t> page, const PageHeader& h, size_t i, bool branch,
                                    Node* out) {
  const size_t size = page.size();
  const size_t offset = Load<uint16_t>(page, kPageHeaderSize + 2 * i);
  if (offset < h.upper || offset % 2 || offset + kNodeHeaderSize > size)
    return "node " + std::to_string(i) + " at offset " + std::to_string(offset) + " is outside the node area " +
           std::to_string(h.upper) + ".." + std::to_string(size);
  const uint16_t lo = Load<uint16_t>(page, offset), hi = Load<uint16_t>(page, offset + 2);
  const uint16_t flags = Load<uint16_t>(page, offset + 4), ksize = Load<uint16_t>(page, offset + 6);
  const size_t key_at = offset + kNodeHeaderSize;
  if (ksize > size - key_at) return "node " + std::to_string(i) + "'s key of " + std::to_string(ksize) + " bytes leaves the page";
  const char* base = reinterpret_cast<const char*>(page.data());
  Node n;
  n.flags = flags;
  n.key = std::string_view(base + key_at, ksize);
  const size_t data_at = key_at + ksize;
  if (branch) {
    n.child = lo | (uint64_t{hi} << 16) | (uint64_t{flags} << 32);
    *out = n;
    return std::nullopt;
  }
  if (flags & ~(kBigData | kSubData | kDupData)) return "node " + std::to_string(i) + " has unknown flags " + Hex(flags);
  n.data_size = lo | (uint32_t{hi} << 16);
  const size_t inline_size = (flags & kBigData) ? sizeof(uint64_t) : n.data_size;
  if (inline_size > size - data_at)
    return "node " + std::to_string(i) + "'s data of " + std::to_string(inline_size) + " bytes leaves the page";
  n.data = std::string_view(base + data_at, inline_size);
  if (flags & kBigData) n.overflow_page = Load<uint64_t>(page, data_at);
  *out = n;
  return std::nullopt;
}

int CompareKeys(std::string_view a, std::string_view b, bool integer_keys) {
  if (integer_keys && a.size() == sizeof(uint64_t) && b.size() == sizeof(uint64_t)) {
    uint64_t x, y;
    std::memcpy(&x, a.data(), 8);
    std::memcpy(&y, b.data(), 8);
    return x < y ? -1 : x > y;
  }
  const int c = std::memcmp(a.data(), b.data(), std::min(a.size(), b.size()));
  if (c) return c < 0 ? -1 : 1;
  return a.size() < b.size() ? -1 : a.size() > b.size();
}

}  // namespace motiondb::store::lmdb
