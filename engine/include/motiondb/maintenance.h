// Working on whole databases, damaged ones included: verifying a database
// that cannot be opened, salvaging its intact captures, and loading a dump.
// (A consistent copy of a healthy database, taken while writers run, is
// Database::Backup.)
//
// None of these needs the source database to open: `VerifyDatabase` and
// `RecoverDatabase` read a damaged data.mdb with motiondb's own page reader,
// never with LMDB (which stops the process on pages it does not expect).
//
// Thread safety: each call is independent; the output database of
// RecoverDatabase and LoadDatabase must not be opened by anyone until the call
// returns.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "motiondb/database.h"
#include "motiondb/status.h"

namespace motiondb {

// Verifies the database in directory `path` as Database::Verify does, also
// when it is too damaged to open: then *report holds why it cannot be opened
// and every problem the page walk finds from each intact meta page (the
// records are not checked, LMDB cannot read them). OK when it could run.
Status VerifyDatabase(const std::filesystem::path& path, VerifyReport* report);

struct RecoverReport {
  uint64_t sequences = 0;            // captures copied (with their frames, skeleton and tags)
  uint64_t skeletons = 0;
  std::vector<std::string> lost;     // one line per capture that could not be copied, and why
  std::vector<std::string> damage;   // what the page reader found damaged
  bool had_index = false;            // the source had an index (never copied: rebuild it)
};

// Copies every intact capture of the database in `from` (which may be
// damaged: truncated, with a damaged meta page, with damaged pages or
// records) into a new database in `to` (which must not exist), keeping its
// id, name, tags, skeleton and frames bit for bit. A capture is intact when
// its sequence record, skeleton and every frame chunk verify and its frames
// hash to its content hash. The index is not copied (rebuild it with
// BuildIndex). The snapshot of the newer intact meta page is read, or of the
// older one when the newer's table directory is unreadable. OK when the
// output database was written, even if captures were lost (see *report).
Status RecoverDatabase(const std::filesystem::path& from, const std::filesystem::path& to, RecoverReport* report);

struct LoadReport {
  uint64_t records = 0;    // dump lines read
  uint64_t sequences = 0;
  bool index = false;      // the dump had an index, and it was rebuilt
};

// Creates the database `to` (which must not exist) from a dump written by
// Database::Dump, read line by line from `next_line` (which returns false at
// the end). Every record of the store comes back as it was dumped (ids,
// names, tags, skeletons, frames bit for bit, counters); when the dump holds
// an index, it is rebuilt from the loaded captures with the dump's index
// parameters (an index built by BuildIndex comes back record for record).
// InvalidArgument names the dump line at fault; on any failure `to` is
// removed again.
Status LoadDatabase(const std::filesystem::path& to, const std::function<bool(std::string* line)>& next_line,
                    LoadReport* report);

}  // namespace motiondb
