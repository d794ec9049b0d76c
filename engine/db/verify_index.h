// The index part of Database::Verify (internal).
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>

#include "engine/store/lmdb_env.h"
#include "motiondb/status.h"

namespace motiondb {

// Checks every index record against the stored sequences (id -> frame count):
// the meta record and every pattern decode; every sequence has its segments
// record and 18 pattern lists whose symbols name existing patterns and whose
// ranges lie inside the sequence; postings and pattern lists agree exactly,
// both ways. Calls `problem` with one line per finding; counts records.
Status VerifyIndex(const store::Txn& txn, const std::map<uint64_t, uint32_t>& sequences,
                   const std::function<void(std::string)>& problem, uint64_t* records);

}  // namespace motiondb
