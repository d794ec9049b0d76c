// Running an LMDB call so that damage it meets comes back as an error instead
// of ending the process.
//
// liblmdb trusts the pages it reads. On a damaged page it may fail one of its
// own assertions, which calls abort(), or follow an offset past the end of the
// file it maps, which raises SIGBUS (SIGSEGV past the map). Checking every
// page before LMDB reads it would cost a walk of the whole file
// (data_file.h's checks at open are O(1); verify walks every page). Instead,
// every LMDB call that reads pages runs inside Guarded():
//
//   - LMDB's assertion callback (mdb_env_set_assert: called before abort())
//     jumps back out of the call;
//   - a SIGBUS or SIGSEGV whose address lies in the map of the environment
//     being called, or in the never-mapped first MiB (LMDB follows a null
//     pointer when a damaged node claims a sub-structure it does not have),
//     jumps back out too. Any other fault, or one outside a guarded call,
//     goes to the handler that was installed before ours (or the default
//     action), unchanged.
//
// Guarded() then returns kTripped and says what happened. Only C frames of
// liblmdb are skipped by the jump (the guarded region holds no C++ object
// with a destructor). The transaction that tripped is left to be aborted and
// the environment is marked damaged (lmdb_env.h), so no write goes on from
// LMDB state the jump may have left half-updated.
//
// The handlers are installed once, by the first Env::Open, with SA_NODEFER so
// that the jump needs no signal-mask restore (sigsetjmp(..., 0) is a few
// register saves per call).
#pragma once

#include <lmdb.h>

#include <csetjmp>
#include <csignal>
#include <cstdint>
#include <string>

namespace motiondb::store {

// A guarded call's return value when LMDB was stopped by an assertion or a fault.
inline constexpr int kTripped = -31999;  // outside errno values and LMDB's codes

namespace guard_internal {

struct Frame {
  sigjmp_buf jump;
  uintptr_t map_begin = 0, map_end = 0;
  volatile int signal = 0;
  volatile uintptr_t address = 0;
  char message[240] = {};
  Frame* outer = nullptr;
};
Frame* Current();
void SetCurrent(Frame* frame);
std::string Describe(const Frame& frame);

}  // namespace guard_internal

// Installs the SIGBUS/SIGSEGV handlers (once per process; later calls do nothing).
void InstallFaultHandlers();
// The callback for mdb_env_set_assert.
extern "C" void LmdbAssertHook(MDB_env* env, const char* message);

// Runs `call` (returning an LMDB code); a fault within [map_begin, map_end)
// or an LMDB assertion makes it return kTripped with *what describing it.
template <typename Call>
int Guarded(uintptr_t map_begin, uintptr_t map_end, std::string* what, Call&& call) {
  guard_internal::Frame frame;
  frame.map_begin = map_begin;
  frame.map_end = map_end;
  frame.outer = guard_internal::Current();
  guard_internal::SetCurrent(&frame);
  if (sigsetjmp(frame.jump, 0) != 0) {
    guard_internal::SetCurrent(frame.outer);
    *what = guard_internal::Describe(frame);
    return kTripped;
  }
  const int rc = call();
  guard_internal::SetCurrent(frame.outer);
  return rc;
}

}  // namespace motiondb::store
