#include "io/interrupt.h"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <thread>

namespace fs = std::filesystem;

namespace neckval {
namespace {
std::atomic<bool> g_interrupted{false};
std::atomic<bool> g_swapped{false};

// The pid after `prefix` in `name` (digits only), or 0.
pid_t pidAfter(const std::string& name, const std::string& prefix) {
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) return 0;
    const std::string digits = name.substr(prefix.size());
    if (digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) return 0;
    return static_cast<pid_t>(std::stol(digits));
}

// The pid of a `NAME.tmp.<pid>` file, or 0.
pid_t tmpPid(const std::string& name) {
    const auto pos = name.rfind(".tmp.");
    return pos == std::string::npos ? 0 : pidAfter(name.substr(pos), ".tmp.");
}

// EPERM: it exists under another user. A reused pid counts as alive (the
// folder is then left, never a live run's removed).
bool processAlive(pid_t pid) {
    return pid == ::getpid() || ::kill(pid, 0) == 0 || errno != ESRCH;
}
}  // namespace

std::vector<std::string> cleanStaleStaging(const std::string& dir) {
    const fs::path target = reportDirPath(dir);
    const std::string base = target.filename().string();
    std::vector<std::string> said;
    std::error_code ec;
    std::vector<fs::path> entries;
    for (const auto& e : fs::directory_iterator(target.parent_path(), ec)) entries.push_back(e.path());
    std::sort(entries.begin(), entries.end());
    for (const auto& p : entries) {
        const std::string n = p.filename().string();
        const pid_t staging = pidAfter(n, base + ".partial."), old = pidAfter(n, base + ".old.");
        const pid_t pid = staging ? staging : old;
        if (!pid || processAlive(pid)) continue;
        const std::string why = " (left by process " + std::to_string(pid) + ", which no longer runs)";
        if (old && !fs::exists(target, ec)) {
            fs::rename(p, target, ec);
            if (!ec) said.push_back("restored the previous report " + target.string() + " from " + p.string() + why);
        } else {
            fs::remove_all(p, ec);
            if (!ec) said.push_back("removed stale " + std::string(staging ? "staging" : "swap") + " folder " +
                                    p.string() + why);
        }
    }
    if (fs::is_directory(target, ec))
        for (const auto& e : fs::directory_iterator(target, ec)) {
            const pid_t pid = tmpPid(e.path().filename().string());
            if (!pid || processAlive(pid) || !e.is_regular_file(ec)) continue;
            if (fs::remove(e.path(), ec))
                said.push_back("removed stale temporary file " + e.path().string() + " (left by process " +
                               std::to_string(pid) + ", which no longer runs)");
        }
    return said;
}

bool interruptRequested() { return g_interrupted.load(); }

void throwIfInterrupted() {
    if (g_interrupted.load()) throw Interrupted("interrupted");
}

void awaitInterruptExit() {
    for (;;) ::pause();
}

std::mutex& reportMutex() {
    static std::mutex m;
    return m;
}

void markReportSwapped() { g_swapped = true; }

std::string reportDirPath(const std::string& dir) {
    fs::path p = fs::absolute(dir).lexically_normal();
    // "DIR/" normalises to "DIR/": its staging would land inside DIR.
    if (!p.has_filename() && p.has_parent_path()) p = p.parent_path();
    return p.string();
}

std::string reportStagingPath(const std::string& dir) {
    const fs::path target = reportDirPath(dir);
    return target.string() + ".partial." + std::to_string(::getpid());
}

struct InterruptGuard::Impl {
    std::string dir, what, marker;
    sigset_t set{}, old{};
    std::atomic<bool> stop{false};
    std::thread waiter;
};

InterruptGuard::InterruptGuard(const std::string& out_dir, const std::string& what, const std::string& marker)
    : impl_(new Impl) {
    impl_->dir = reportDirPath(out_dir);
    impl_->what = what;
    impl_->marker = marker;
    sigemptyset(&impl_->set);
    sigaddset(&impl_->set, SIGINT);
    sigaddset(&impl_->set, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &impl_->set, &impl_->old);
    Impl* im = impl_;
    im->waiter = std::thread([im] {
        const timespec tick{0, 100 * 1000 * 1000};
        while (!im->stop.load()) {
            const int sig = sigtimedwait(&im->set, nullptr, &tick);
            if (sig < 0) continue;  // timeout or EINTR
            g_interrupted = true;
            // Wait for a swap in progress; a report writer sees the flag at
            // its next file and removes its staging folder itself.
            std::lock_guard<std::mutex> lock(reportMutex());
            std::error_code ec;
            fs::remove_all(reportStagingPath(im->dir), ec);
            for (const auto& e : fs::directory_iterator(im->dir, ec))
                if (tmpPid(e.path().filename().string()) == ::getpid()) fs::remove(e.path(), ec);
            const bool previous = fs::exists(fs::path(im->dir) / im->marker, ec);
            const char *d = im->dir.c_str(), *w = im->what.c_str();
            if (g_swapped.load())
                std::fprintf(stderr, "interrupted: the new %s in %s was already complete\n", w, d);
            else if (previous)
                std::fprintf(stderr, "interrupted: previous %s in %s left intact\n", w, d);
            else
                std::fprintf(stderr, "interrupted: no %s written to %s\n", w, d);
            std::fflush(stderr);
            ::_exit(128 + sig);
        }
    });
}

InterruptGuard::~InterruptGuard() {
    impl_->stop = true;
    impl_->waiter.join();
    pthread_sigmask(SIG_SETMASK, &impl_->old, nullptr);
    delete impl_;
}

SwapLock::SwapLock(const std::string& dir) {
    const fs::path parent = fs::path(reportDirPath(dir)).parent_path();
    fd_ = ::open(parent.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd_ < 0)
        throw std::runtime_error(parent.string() + ": cannot open the report's parent folder to lock it: " +
                                 std::strerror(errno));
    while (::flock(fd_, LOCK_EX) != 0) {
        if (errno == EINTR) continue;
        const int e = errno;
        ::close(fd_);
        throw std::runtime_error(parent.string() + ": cannot lock the report's parent folder: " + std::strerror(e));
    }
}

SwapLock::~SwapLock() {
    if (fd_ >= 0) {
        ::flock(fd_, LOCK_UN);
        ::close(fd_);
    }
}

}  // namespace neckval
