// A read-only walk over the pages of an LMDB data file, done by motiondb's
// own code (lmdb_format.h), never by LMDB: LMDB trusts every page it reads and
// stops the process (an assertion, or SIGBUS past the end of a truncated file)
// on pages it does not expect, where this walk reports what is wrong and goes
// on with the rest.
//
// From one meta page it checks every page the snapshot uses: the page's own
// number and kind, its header bounds, each node's offset and sizes, keys in
// order within the page and within the range its parent gives it, every leaf
// at the tree's depth, overflow runs inside the file with their header's page
// count, the counts each tree records (entries, branch, leaf and overflow
// pages), the free-page lists; and, as LMDB's own audit does, that every page
// after the two meta pages is used exactly once, by a tree or the free list.
// A damaged page's subtree is skipped, so one bad page is one finding.
//
// `on_record` (optional) receives every key/value the walk can read from the
// named tables: `motiondb recover` salvages a database with it.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/store/lmdb_format.h"

namespace motiondb::store {

struct PageWalkOptions {
  // Descend into every named table; false checks only the main tree (the
  // table directory) and each table's root page, a few pages in all.
  bool tables = true;
  // Check the free-page tree and account for every page (needs `tables`).
  bool free_pages = true;
  // Called with (table, key, value) for every record the walk can read.
  std::function<void(std::string_view, std::string_view, std::string_view)> on_record;
  // Called after every `release_every` pages walked: the owner of the
  // bytes may unmap those read so far (WalkSnapshot does), so a walk of a
  // big file does not hold all of it in the resident set.
  std::function<void()> release;
  uint64_t release_every = 4096;
};

struct PageWalkReport {
  std::vector<std::string> problems;  // one line each, the first kMaxProblems
  uint64_t problem_count = 0;         // all of them
  std::vector<std::string> tables;    // the named tables found, in key order
  uint64_t pages_walked = 0;          // branch, leaf and overflow pages checked
  uint64_t main_tree_values = 0;      // plain values in the main tree (not motiondb's)
  std::vector<bool> used;             // by page: a meta page or a page of a tree (not free)
  std::vector<bool> checked;          // by page: a branch, leaf or first overflow page, whose
                                      // header the walk checked (the rest of an overflow run
                                      // is value bytes: the record's checksum covers them)
  bool ok() const { return problem_count == 0; }
  static constexpr size_t kMaxProblems = 200;
};

// Walks the snapshot `meta` (already accepted by lmdb::MetaProblem) in
// `file`, the bytes of data.mdb (pages past its end are reported, never read).
void WalkPages(std::span<const uint8_t> file, const lmdb::MetaPage& meta, const PageWalkOptions& options,
               PageWalkReport* report);

}  // namespace motiondb::store
