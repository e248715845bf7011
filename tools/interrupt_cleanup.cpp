#include "tools/interrupt_cleanup.hpp"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstring>
#include <thread>

#include "io/temporary_paths.hpp"

namespace sspc::tools {

namespace {

constexpr int kInterruptedStatus = 1;  // as any other failed run

sigset_t interrupt_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);
  return set;
}

[[noreturn]] void wait_and_clean_up(sigset_t set) {
  int signal = 0;
  while (sigwait(&set, &signal) != 0) {
  }
  io::TemporaryPaths::of_process().remove_all_and_hold();
  const char* name = sigabbrev_np(signal);
  std::fprintf(stderr, "\nsspc: error: interrupted by SIG%s: output not written, temporary files removed\n",
               name ? name : "?");
  std::fflush(stderr);
  // Not exit(): other threads are still running and static destructors
  // must not run under them.
  ::_exit(kInterruptedStatus);
}

}  // namespace

void remove_temporaries_on_interrupt() {
  // A reader that goes away (`sspc decompress x.sspc -o - | head`) makes
  // the next write fail with EPIPE, an Io error that removes the
  // temporaries like any other, where SIGPIPE would kill the process and
  // leave a compress run's buckets behind.
  std::signal(SIGPIPE, SIG_IGN);
  const sigset_t set = interrupt_signals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  // Detached: it ends with the process, and never returns otherwise.
  std::thread(wait_and_clean_up, set).detach();
}

}  // namespace sspc::tools
