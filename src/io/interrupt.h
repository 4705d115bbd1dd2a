// Interrupts (SIGINT, SIGTERM) and concurrent writers of one report folder.
//
// A report DIR is built in DIR.partial.<pid> and swapped in when complete
// (report/report.h writeReport). This file gives the two guarantees around
// that swap:
//  - InterruptGuard (installed by `neckval run` and `sweep`): SIGINT/SIGTERM
//    are blocked in every thread and taken by one waiter thread, which
//    waits until no swap is in progress (reportMutex()), removes
//    DIR.partial.<pid> and DIR/*.tmp.<pid>, prints "interrupted: previous
//    report in DIR left intact" (or that the new one was already complete;
//    "sweep" and DIR/sweep.csv for a sweep) and exits with 128 + the signal
//    number. A report writer checks interruptRequested() between files and
//    abandons its staging folder.
//  - SwapLock: an advisory flock(2) on the folder that holds DIR, held for
//    the few renames of the swap, so two runs into the same DIR swap one
//    after the other and DIR is always one complete report (the last one).
//  - cleanStaleStaging: what a SIGKILLed run left beside DIR is removed by
//    the next writer, but only for processes that no longer run.
#pragma once
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace neckval {

class Interrupted : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

bool interruptRequested();
// Throws Interrupted when a signal has been received.
void throwIfInterrupted();
// Never returns: parks the calling thread while the waiter thread exits the
// process (used by a thread that unwound because of an interrupt).
[[noreturn]] void awaitInterruptExit();

// Held by the report writer while it builds and swaps a report in.
std::mutex& reportMutex();
// Set by the report writer (under reportMutex) once DIR holds the new report.
void markReportSwapped();

// DIR absolute and normalised, without a trailing '/'.
std::string reportDirPath(const std::string& dir);
// DIR.partial.<pid> for reportDirPath(DIR).
std::string reportStagingPath(const std::string& dir);

// Removes DIR.partial.<pid> folders and DIR/*.tmp.<pid> files of processes
// that no longer run (SIGKILL, power loss), and DIR.old.<pid>: removed if
// DIR exists, else renamed back to DIR (the process died between the
// swap's two renames, DIR.old is the previous report). A live process's
// folders (a concurrent run) are left alone. Call under SwapLock(DIR).
// Returns one line per action, for the user.
std::vector<std::string> cleanStaleStaging(const std::string& dir);

class InterruptGuard {
public:
    // Call before any worker thread is started (they inherit the mask).
    // `what` names the output in the messages; DIR/`marker` exists when DIR
    // holds a complete one (a report's index.html, a sweep's sweep.csv).
    explicit InterruptGuard(const std::string& out_dir, const std::string& what = "report",
                            const std::string& marker = "index.html");
    ~InterruptGuard();
    InterruptGuard(const InterruptGuard&) = delete;
    InterruptGuard& operator=(const InterruptGuard&) = delete;

private:
    struct Impl;
    Impl* impl_;
};

class SwapLock {
public:
    // Blocks until the exclusive lock on DIR's parent folder is held.
    explicit SwapLock(const std::string& dir);
    ~SwapLock();
    SwapLock(const SwapLock&) = delete;
    SwapLock& operator=(const SwapLock&) = delete;

private:
    int fd_ = -1;
};

}  // namespace neckval
