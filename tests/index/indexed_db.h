// Helpers of the index tests: small synthetic databases, indexed and
// verified, and edits of their records below the API.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/store/lmdb_env.h"
#include "motiondb/database.h"
#include "tools/synth/synth.h"

namespace motiondb::testing {

// The synthetic captures of the index tests: short (3-5 s), from a fixed seed.
synth::SynthOptions Small();

std::unique_ptr<Database> Open(const std::filesystem::path& path);

// Ingests synthetic captures first..last-1 (of Small()), labelled by content.
void IngestRange(Database& db, uint64_t first, uint64_t last);

void ExpectVerifies(const Database& db);

// A database at `path` holding the first `count` synthetic captures, indexed
// and verified clean, then closed: ready for a test to damage its records.
void MakeIndexedDatabase(const std::filesystem::path& path, uint64_t count);

// Rewrites records of the database at `path` through the store, below the API.
void Tamper(const std::filesystem::path& path, const std::function<Status(store::WriteTxn&)>& edit);

// What `verify` reports of the database at `path`, opened read-only.
std::vector<std::string> VerifyProblems(const std::filesystem::path& path);

}  // namespace motiondb::testing
