// Database::Remove: one write transaction deleting a sequence and everything
// derived from it — also when its own record is damaged, so that a capture
// that no longer reads can still be taken out (its id is the record's key,
// and the name and content-hash entries that point to it are found by their
// values).
#include <charconv>
#include <vector>

#include "engine/db/database_impl.h"
#include "engine/index/index_store.h"
#include "engine/store/catalog.h"
#include "format/keys.h"
#include "motiondb/database.h"

namespace motiondb {

namespace {

using format::RecordType;
using store::Table;

// The id `id_or_name` names: a stored sequence key (whatever its record
// holds), else a name entry's target.
Status ResolveId(const store::Txn& txn, std::string_view id_or_name, uint64_t* id) {
  auto [end, ec] = std::from_chars(id_or_name.data(), id_or_name.data() + id_or_name.size(), *id);
  std::string_view value;
  if (ec == std::errc() && end == id_or_name.data() + id_or_name.size()) {
    Status s = txn.Get(Table::kSequences, format::IdKey(*id), &value);
    if (!s.IsNotFound()) return s;
  }
  Status s = txn.Get(Table::kNames, id_or_name, &value);
  if (s.IsNotFound()) return Status::NotFound("no sequence with id or name '" + std::string(id_or_name) + "'");
  MOTIONDB_RETURN_IF_ERROR(s);
  s = store::DecodeIdRef(RecordType::kNameRef, id_or_name, value, id);
  if (s.IsCorruption()) return Status::Corruption(s.message() + "; remove the sequence by its id instead");
  return s;
}

// Deletes every entry of `table` (names or hashes) whose reference decodes to `id`.
Status DeleteRefsTo(store::WriteTxn& txn, Table table, RecordType type, uint64_t id) {
  std::vector<std::string> keys;
  MOTIONDB_RETURN_IF_ERROR(txn.Scan(table, "", [&](std::string_view k, std::string_view v) {
    uint64_t target = 0;
    if (store::DecodeIdRef(type, k, v, &target).ok() && target == id) keys.emplace_back(k);
    return true;
  }));
  for (const std::string& k : keys) MOTIONDB_RETURN_IF_ERROR(txn.Delete(table, k));
  return Status::OK();
}

Status RemoveIn(store::WriteTxn& txn, std::string_view id_or_name) {
  uint64_t id = 0;
  MOTIONDB_RETURN_IF_ERROR(ResolveId(txn, id_or_name, &id));
  store::SequenceRow row;
  Status s = store::LoadSequence(txn, id, &row);
  if (!s.ok() && !s.IsCorruption()) return s;
  MOTIONDB_RETURN_IF_ERROR(txn.DeletePrefix(Table::kFrames, format::IdKey(id)));
  MOTIONDB_RETURN_IF_ERROR(txn.Delete(Table::kSequences, format::IdKey(id)));
  if (s.ok()) {
    MOTIONDB_RETURN_IF_ERROR(txn.Delete(Table::kNames, row.info.name));
    MOTIONDB_RETURN_IF_ERROR(txn.Delete(Table::kHashes, format::IdKey(row.info.content_hash)));
  } else {
    // A damaged record names neither: find the entries by what they point to.
    MOTIONDB_RETURN_IF_ERROR(DeleteRefsTo(txn, Table::kNames, RecordType::kNameRef, id));
    MOTIONDB_RETURN_IF_ERROR(DeleteRefsTo(txn, Table::kHashes, RecordType::kHashRef, id));
  }
  index::IndexMeta meta;
  bool exists = false;
  MOTIONDB_RETURN_IF_ERROR(index::LoadIndexMeta(txn, &meta, &exists));
  // An index of another layout is left alone: its records cannot be edited by
  // today's rules, nothing reads it until it is rebuilt, and the rebuild
  // starts from the captures, without this one.
  if (!exists || !index::CheckIndexLayout(meta.params).ok()) return Status::OK();
  MOTIONDB_RETURN_IF_ERROR(index::UnindexSequence(txn, id));
  ++meta.generation;
  return txn.Put(Table::kMeta, format::kIndexMetaKey, index::EncodeIndexMeta(meta));
}

}  // namespace

Status Database::Remove(std::string_view id_or_name) {
  return impl_->Call([&] {
    return impl_->env->Write([&](store::WriteTxn& txn) { return RemoveIn(txn, id_or_name); });
  });
}

}  // namespace motiondb
