// LMDB's own on-disk layout (data.mdb), as liblmdb 0.9 writes it on a 64-bit
// little-endian machine (MDB_DATA_VERSION 1; the names are mdb.c's). LMDB
// keeps no checksums and trusts every page it reads, so motiondb reads these
// structures itself to check a file before LMDB touches it (data_file.h) and
// to walk and salvage it without LMDB (page_walk.h). Every accessor here reads
// through bounds-checked views: a page of any bytes decodes to values, never
// to a read outside the page.
//
// The file is an array of pages of `page_size` bytes:
//
//   page 0, page 1   meta pages: the newer (greater txnid) is the database
//   page 2 ...       branch, leaf and overflow pages of the B+trees, free pages
//
// Page header (16 bytes), then the page's body:
//   u64 pgno        the page's own number
//   u16 pad         key size of LEAF2 pages (unused here)
//   u16 flags       P_BRANCH | P_LEAF | P_OVERFLOW | P_META (| P_LEAF2)
//   u16 lower       end of the node-offset array (16 + 2 * keys)
//   u16 upper       start of the node area          (an overflow page keeps
//                                                    u32 pages here instead)
//   u16 ptrs[keys]  offsets of the nodes from the page start, in key order
//
// Meta page body: u32 magic 0xBEEFC0DE, u32 version 1, u64 address, u64
// mapsize, MDB_db free, MDB_db main, u64 last_pg, u64 txnid. The free tree's
// `pad` holds the page size.
// MDB_db (48 bytes): u32 pad, u16 flags, u16 depth, u64 branch_pages,
// leaf_pages, overflow_pages, entries, root (all-ones when empty).
// Node: u16 lo, u16 hi, u16 flags, u16 ksize, key, data. A leaf node's data
// size is lo | hi << 16, its data inline or (F_BIGDATA) a u64 overflow page
// number; a branch node's child page is lo | hi << 16 | flags << 32.
// The main tree maps each named table to its MDB_db (F_SUBDATA); the free
// tree maps a txnid (u64 key) to the pages it freed (u64 count, then that
// many page numbers, descending).
#pragma once

#include <cstdint>
#include <cstring>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace motiondb::store::lmdb {

inline constexpr uint32_t kMagic = 0xBEEFC0DE;
inline constexpr uint32_t kDataVersion = 1;
inline constexpr uint64_t kInvalidPage = ~uint64_t{0};
inline constexpr uint64_t kMetaPages = 2;
inline constexpr size_t kPageHeaderSize = 16;
inline constexpr size_t kNodeHeaderSize = 8;
inline constexpr size_t kDbRecordSize = 48;
inline constexpr size_t kMetaSize = 136;  // MDB_meta after the page header
inline constexpr size_t kMaxKeySize = 511;  // MDB_MAXKEYSIZE of liblmdb 0.9
inline constexpr int kMaxDepth = 32;        // CURSOR_STACK: LMDB cannot descend deeper
inline constexpr uint32_t kMinPageSize = 512, kMaxPageSize = 32768;

// Page flags (mp_flags).
inline constexpr uint16_t kBranch = 0x01, kLeaf = 0x02, kOverflow = 0x04, kMetaPage = 0x08, kLeaf2 = 0x20;
// Node flags (mn_flags of a leaf node).
inline constexpr uint16_t kBigData = 0x01, kSubData = 0x02, kDupData = 0x04;
// Table flags (md_flags) LMDB persists.
inline constexpr uint16_t kIntegerKey = 0x08, kDupSort = 0x04;

template <typename T>
T Load(std::span<const uint8_t> bytes, size_t offset) {
  T v{};
  if (offset <= bytes.size() && sizeof(T) <= bytes.size() - offset) std::memcpy(&v, bytes.data() + offset, sizeof(T));
  return v;
}

struct DbRecord {  // MDB_db
  uint32_t pad = 0;
  uint16_t flags = 0;
  uint16_t depth = 0;
  uint64_t branch_pages = 0, leaf_pages = 0, overflow_pages = 0, entries = 0;
  uint64_t root = kInvalidPage;
};
DbRecord ReadDbRecord(std::span<const uint8_t> bytes);

struct MetaPage {  // the page header's pgno and flags, and MDB_meta
  uint64_t pgno = 0;
  uint16_t flags = 0;
  uint32_t magic = 0, version = 0;
  uint64_t mapsize = 0;
  DbRecord free_db, main_db;
  uint64_t last_page = 0;
  uint64_t txnid = 0;
  uint32_t page_size() const { return free_db.pad; }
};
// Decodes meta page `index` (0 or 1) from `page`, the bytes of that page.
MetaPage ReadMetaPage(std::span<const uint8_t> page);
// Why `meta` (read from page `index` of a file of `file_bytes`) cannot be
// used, or nullopt when it can: flags, page number, magic, version, page
// size, the trees' roots and depths against the last page. The file's size is
// checked separately (it is the one finding that needs no LMDB knowledge).
std::optional<std::string> MetaProblem(const MetaPage& meta, uint64_t index);
// The part of MetaProblem LMDB itself checks of both meta pages at open:
// flags, page number, magic, version, page size.
std::optional<std::string> MetaPageProblem(const MetaPage& meta, uint64_t index);

struct PageHeader {
  uint64_t pgno = 0;
  uint16_t flags = 0;
  uint16_t lower = 0, upper = 0;
  uint32_t overflow_pages = 0;  // same bytes as lower/upper, for P_OVERFLOW
  size_t keys() const { return lower >= kPageHeaderSize ? (lower - kPageHeaderSize) / 2 : 0; }
};
PageHeader ReadPageHeader(std::span<const uint8_t> page);

// One node of a branch or leaf page, located and bounds-checked.
struct Node {
  uint16_t flags = 0;
  std::string_view key;
  uint64_t child = 0;          // branch: the child page
  uint32_t data_size = 0;      // leaf: the value's size
  std::string_view data;       // leaf: inline data (F_BIGDATA: the 8-byte page number)
  uint64_t overflow_page = 0;  // leaf F_BIGDATA: the value's first overflow page
};
// Node `i` of `page`, or the reason it cannot be one (an offset or size that
// leaves the page, odd alignment).
std::optional<std::string> ReadNode(std::span<const uint8_t> page, const PageHeader& header, size_t i, bool branch,
                                    Node* out);

// Pages an overflow value of `size` bytes occupies (OVPAGES).
inline uint64_t OverflowPages(uint64_t size, uint32_t page_size) {
  return (kPageHeaderSize - 1 + size) / page_size + 1;
}

// The order LMDB keeps keys in: bytewise (memcmp, then length), or native
// unsigned integers for MDB_INTEGERKEY tables (the free tree).
int CompareKeys(std::string_view a, std::string_view b, bool integer_keys);

}  // namespace motiondb::store::lmdb
