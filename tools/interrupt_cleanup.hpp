#pragma once
// SIGINT, SIGTERM and SIGHUP end a run the way a failure does: the
// temporary files and directories it made (io::TemporaryPaths) are removed,
// stderr says so, and the exit status is 1. The signals are blocked in
// every thread and taken by one thread of their own with sigwait, so the
// cleanup runs as ordinary code rather than inside a signal handler, and
// no worker is interrupted in the middle of a system call. SIGPIPE is
// ignored, so that a closed output pipe is a failed write (exit 1, the
// temporaries removed) rather than a kill.
namespace sspc::tools {

// Call first thing in main, before any other thread exists: threads
// inherit the blocked signals from the thread that starts them.
void remove_temporaries_on_interrupt();

}  // namespace sspc::tools
