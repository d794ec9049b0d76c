// data.mdb read as bytes, without LMDB: the checks made before LMDB may touch
// the file, and the input of verify's page walk and of recover.
//
// Why before LMDB: liblmdb maps the file and trusts it. A file shorter than
// the last page its meta page names makes LMDB's reads past the end of the
// file die with SIGBUS; a damaged meta page makes it refuse with "not an LMDB
// file" (and both meta pages must be intact for it to open at all); a zero-
// length file is taken for a new database and overwritten. So every open first
// reads the two meta pages and the table directory here (a handful of pages,
// whatever the size of the database) and refuses a damaged file with
// "database damaged: <file>: <what>".
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "engine/store/lmdb_format.h"
#include "engine/store/page_walk.h"
#include "motiondb/status.h"

namespace motiondb::store {

// Corruption("database damaged: <file>: <what>"): the one form every report of
// a damaged database takes, so tools and users can tell it from other errors.
Status Damaged(std::string_view file, std::string_view what);
inline constexpr std::string_view kDamagedPrefix = "database damaged: ";
// `s` as a damage report of `file` when it is Corruption (once), else `s`.
Status AsDamage(const Status& s, std::string_view file);

class DataFile {
 public:
  // Maps `path` read-only. NotFound when it does not exist, IOError when it
  // cannot be read.
  static Status Open(const std::string& path, std::unique_ptr<DataFile>* out);
  ~DataFile();
  DataFile(const DataFile&) = delete;
  DataFile& operator=(const DataFile&) = delete;

  const std::string& path() const { return path_; }
  std::span<const uint8_t> bytes() const { return {data_, size_}; }

  // Meta page `index` (0 or 1) and why it cannot be used (nullopt: usable,
  // and the file holds every page it names). Page 1 is found at the page size
  // page 0 gives, or, when page 0 is damaged, at the first power of two where
  // a meta page numbered 1 sits.
  struct Meta {
    lmdb::MetaPage page;
    std::optional<std::string> problem;
    bool truncated = false;  // the only problem: the file ends before the pages it names
    bool readable() const { return !problem || truncated; }  // a snapshot to salvage from
  };
  Meta meta(int index) const;
  // The usable meta page with the greatest txnid (LMDB's choice), the other
  // one as a fallback; nullopt when neither is usable.
  std::optional<lmdb::MetaPage> NewestMeta() const;

 private:
  DataFile() = default;
  std::string path_;
  const uint8_t* data_ = nullptr;
  uint64_t size_ = 0;
};

// The checks every open makes (before LMDB opens the file): the file holds
// two intact meta pages of one page size, every page they name, and an intact
// table directory (the main tree) whose tables' root pages are sound.
// OK, or Damaged(...) naming the first problem found.
Status CheckAtOpen(const std::string& data_path);

// The whole walk of the snapshot whose meta page has `txnid` (the caller
// holds an LMDB read transaction of that txnid, so no writer can reuse its
// pages meanwhile). `found` is false when neither meta page holds that txnid
// any more (a writer committed twice since): take a newer snapshot and retry.
Status WalkSnapshot(const std::string& data_path, uint64_t txnid, const PageWalkOptions& options,
                    PageWalkReport* report, bool* found);

}  // namespace motiondb::store
