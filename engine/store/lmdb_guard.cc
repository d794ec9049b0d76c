#include "engine/store/lmdb_guard.h"

#include <cstring>
#include <mutex>

namespace motiondb::store {

namespace guard_internal {

namespace {
// Initial-exec TLS: reading it in a signal handler never allocates.
__attribute__((tls_model("initial-exec"))) thread_local Frame* t_current = nullptr;
}  // namespace

Frame* Current() { return t_current; }
void SetCurrent(Frame* frame) { t_current = frame; }

std::string Describe(const Frame& f) {
  if (f.signal == 0) return std::string("LMDB stopped on a failed assertion (") + f.message + ")";
  const char* name = f.signal == SIGBUS ? "SIGBUS" : "SIGSEGV";
  if (f.address < f.map_begin || f.address >= f.map_end)
    return std::string("LMDB followed a damaged page to a null pointer (") + name + ")";
  return std::string("LMDB followed a damaged page past the end of the file (") + name + " at map offset " +
         std::to_string(f.address - f.map_begin) + ")";
}

}  // namespace guard_internal

namespace {

using guard_internal::Frame;
using guard_internal::t_current;

struct sigaction g_previous_bus, g_previous_segv;

// Passes a fault that is not LMDB's on to whoever handled it before us.
void PassOn(int sig, siginfo_t* info, void* context) {
  const struct sigaction& previous = sig == SIGBUS ? g_previous_bus : g_previous_segv;
  if (previous.sa_flags & SA_SIGINFO) return previous.sa_sigaction(sig, info, context);
  if (previous.sa_handler != SIG_DFL && previous.sa_handler != SIG_IGN) return previous.sa_handler(sig);
  // The default action: restore it and return, so the faulting instruction
  // runs again and the process ends (with a core) as if we were not here.
  struct sigaction dfl = {};
  dfl.sa_handler = SIG_DFL;
  sigaction(sig, &dfl, nullptr);
}

// Addresses below this are never mapped (Linux keeps the first 64 KiB, and
// more, unmapped): a fault there is a null pointer plus an offset, which LMDB
// follows when a damaged node's flags claim a structure it does not have
// (F_DUPDATA in a table without duplicates: the sub-cursor it reads is null).
constexpr uintptr_t kNullRegion = 1 << 20;

void OnFault(int sig, siginfo_t* info, void* context) {
  Frame* f = t_current;
  const uintptr_t address = reinterpret_cast<uintptr_t>(info->si_addr);
  if (f && ((address >= f->map_begin && address < f->map_end) || address < kNullRegion)) {
    f->signal = sig;
    f->address = address;
    siglongjmp(f->jump, 1);
  }
  PassOn(sig, info, context);
}

}  // namespace

void InstallFaultHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    struct sigaction action = {};
    action.sa_sigaction = OnFault;
    action.sa_flags = SA_SIGINFO | SA_NODEFER | SA_ONSTACK;
    sigemptyset(&action.sa_mask);
    sigaction(SIGBUS, &action, &g_previous_bus);
    sigaction(SIGSEGV, &action, &g_previous_segv);
  });
}

extern "C" void LmdbAssertHook(MDB_env*, const char* message) {
  Frame* f = t_current;
  if (!f) return;  // outside a guarded call: LMDB goes on to abort(), as it always did
  std::strncpy(f->message, message ? message : "", sizeof f->message - 1);
  f->signal = 0;
  siglongjmp(f->jump, 1);
}

}  // namespace motiondb::store
