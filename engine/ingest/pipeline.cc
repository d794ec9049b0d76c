#include "engine/ingest/pipeline.h"

#include <condition_variable>
#include <mutex>
#include <system_error>
#include <thread>

namespace motiondb::ingest {

namespace {

// A job's captures, made ready by a worker, and whether they are.
struct Slot {
  std::vector<PipelineItem> items;
  bool ready = false;
};

// Sets the outcome of a capture the writer stored (or tried to): `failed`
// when its transaction failed, which stops the run.
void SetOutcome(const IngestResult& result, const Status& status, bool failed, PipelineItem* item) {
  FileOutcome& outcome = item->outcome;
  outcome.result = result;
  outcome.status = status;
  outcome.stops = failed;
  // Name the file in the errors, as Prepare's are.
  if (!outcome.status.ok() && outcome.file) outcome.status = outcome.status.WithContext(outcome.file->path.string());
}

}  // namespace

Status RunIngestPipeline(Database& db, size_t count,
                         const std::function<void(size_t, std::vector<PipelineItem>*)>& prepare,
                         const std::function<void(const PipelineItem&, size_t)>& report) {
  // Workers take jobs in order, at most `ahead` past the one the writer
  // waits for: enough for a full group while the writer commits the last.
  const size_t threads = std::min<size_t>(std::max(1u, std::thread::hardware_concurrency()), count);
  const size_t ahead = kMaxGroupCaptures + 2 * threads;
  std::vector<Slot> slots(count);
  std::mutex mutex;
  std::condition_variable slot_ready, room;
  size_t next_job = 0, writing = 0;  // the next job a worker takes; the next job the writer stores
  bool stop = false;
  auto work = [&] {
    for (;;) {
      size_t job;
      {
        std::unique_lock<std::mutex> lock(mutex);
        room.wait(lock, [&] { return stop || next_job >= count || next_job < writing + ahead; });
        if (stop || next_job >= count) return;
        job = next_job++;
      }
      prepare(job, &slots[job].items);
      std::lock_guard<std::mutex> lock(mutex);
      slots[job].ready = true;
      slot_ready.notify_all();
    }
  };
  std::vector<std::thread> workers;
  try {
    for (size_t t = 0; t < threads; ++t) workers.emplace_back(work);
  } catch (const std::system_error&) {
    // No more threads: the writer prepares what no worker took (below).
  }

  Status failure;
  while (writing < count && failure.ok()) {
    // The group: the next job, then every following one already prepared;
    // it ends early at a capture whose preparation found the database
    // failing (FileOutcome::stops), which is reported and stops the run.
    size_t end = writing;
    const PipelineItem* halt = nullptr;
    {
      std::unique_lock<std::mutex> lock(mutex);
      if (next_job == writing) {  // no worker has taken it: prepare it here
        ++next_job;
        lock.unlock();
        prepare(writing, &slots[writing].items);
        lock.lock();
        slots[writing].ready = true;
      }
      slot_ready.wait(lock, [&] { return slots[writing].ready; });
      size_t captures = 0;
      uint64_t bytes = 0;
      while (halt == nullptr && end < count && slots[end].ready &&
             (end == writing || (captures < kMaxGroupCaptures && bytes < kMaxGroupBytes))) {
        for (const PipelineItem& item : slots[end].items) {
          if (item.outcome.stops) {
            halt = &item;
            break;
          }
          ++captures, bytes += item.prepared.encoded_bytes();
        }
        ++end;
      }
    }
    std::vector<PreparedCapture> group;
    std::vector<PipelineItem*> stored;  // the items whose capture is in `group`
    for (size_t job = writing; job < end; ++job)
      for (PipelineItem& item : slots[job].items) {
        if (&item == halt) break;
        if (item.outcome.status.ok()) group.push_back(std::move(item.prepared)), stored.push_back(&item);
      }
    if (!group.empty()) {
      std::vector<IngestResult> results;
      std::vector<Status> statuses;
      const Status written = db.IngestPrepared(group, &results, &statuses);
      for (size_t i = 0; i < stored.size(); ++i) SetOutcome(results[i], statuses[i], !written.ok(), stored[i]);
      // A failed group stored nothing. Its captures are stored again one per
      // transaction, up to the first that fails alone, so the run stops at
      // the first capture that does not fit (a full disk), as it would with
      // one transaction per capture, and not at the first group.
      for (size_t i = 0; !written.ok() && group.size() > 1 && i < group.size(); ++i) {
        std::vector<PreparedCapture> one(1);
        one[0] = std::move(group[i]);
        const Status alone = db.IngestPrepared(one, &results, &statuses);
        SetOutcome(results[0], statuses[0], !alone.ok(), stored[i]);
        if (!alone.ok()) break;
      }
    }
    // Report in order, up to the first capture that stops the run (the
    // halting one, or the first that failed alone): the rest of the group is
    // left unreported, as later jobs are, since none of it is stored.
    for (size_t job = writing; job < end && failure.ok(); ++job) {
      for (const PipelineItem& item : slots[job].items) {
        report(item, job);
        if (item.outcome.stops) {
          failure = item.outcome.status;
          break;
        }
      }
    }
    for (size_t job = writing; job < end; ++job) slots[job] = Slot();  // free the captures
    std::lock_guard<std::mutex> lock(mutex);
    writing = end;
    if (!failure.ok()) stop = true;
    room.notify_all();
  }
  {
    std::lock_guard<std::mutex> lock(mutex);
    stop = true;
    room.notify_all();
  }
  for (std::thread& w : workers) w.join();
  return failure;
}

}  // namespace motiondb::ingest
