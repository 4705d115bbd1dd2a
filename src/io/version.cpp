#include "io/version.h"

#include <unistd.h>

#include <mutex>

#include "neckval_version.h"

namespace neckval {

namespace {
std::mutex& commandMutex() {
    static std::mutex m;
    return m;
}
std::string& commandText() {
    static std::string s;
    return s;
}
}  // namespace

std::string versionString() { return NECKVAL_VERSION; }
std::string gitCommit() { return NECKVAL_GIT_COMMIT; }

void setCommandLine(const std::vector<std::string>& argv) {
    std::string s;
    for (const auto& a : argv) {
        if (!s.empty()) s += ' ';
        s += a.find_first_of(" \t\"'") == std::string::npos && !a.empty() ? a : "'" + a + "'";
    }
    const std::lock_guard<std::mutex> lock(commandMutex());
    commandText() = s;
}

std::string commandLine() {
    const std::lock_guard<std::mutex> lock(commandMutex());
    return commandText();
}

std::string hostName() {
    char buf[256] = {0};
    if (::gethostname(buf, sizeof buf - 1) != 0) return "unknown";
    return buf;
}

}  // namespace neckval
