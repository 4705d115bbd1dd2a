// A real browser for the report tests: Debian's headless Chromium driven over
// the Chrome DevTools Protocol on a pipe (--remote-debugging-pipe: JSON
// messages, each ended by a NUL byte, commands on the child's fd 3, replies
// and events on its fd 4). No Node, no WebDriver: the protocol's four
// domains used here (Target, Page, Runtime, Log) are small and stable.
//
// What a page load collects: every console message of level error or
// warning, uncaught exceptions, failed resource loads (a missing picture
// shows as Log "Failed to load resource" and Network.loadingFailed), and
// whatever a test evaluates in the page (Runtime.evaluate, returnByValue).
// Limits: one tab at a time; navigation waits for the load event (pictures
// included), with a time limit; the page is read as rendered at that
// moment (the report has no script, so nothing changes after load).
#pragma once
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace neckval_test {

inline const char* kChromium = "/usr/bin/chromium";

class Browser {
public:
    using json = nlohmann::json;

    // Starts Chromium headless with its own empty profile under `profile`.
    // Throws if it cannot start (no Chromium: scripts/install-deps.sh
    // installs Debian's `chromium`).
    explicit Browser(const std::filesystem::path& profile, int width = 1400, int height = 1000) {
        if (::access(kChromium, X_OK) != 0)
            throw std::runtime_error(std::string(kChromium) + " not found: scripts/install-deps.sh installs Debian's chromium");
        std::filesystem::create_directories(profile);
        int toChild[2], fromChild[2];
        if (::pipe(toChild) != 0 || ::pipe(fromChild) != 0) throw std::runtime_error("pipe failed");
        pid_ = ::fork();
        if (pid_ == 0) {
            // fd 3: commands in, fd 4: replies out (Chromium's pipe convention).
            ::dup2(toChild[0], 3);
            ::dup2(fromChild[1], 4);
            const int devnull = ::open("/dev/null", O_WRONLY);
            ::dup2(devnull, 1);
            ::dup2(devnull, 2);
            for (int fd = 5; fd < 1024; ++fd) ::close(fd);
            const std::string win = "--window-size=" + std::to_string(width) + "," + std::to_string(height);
            const std::string dir = "--user-data-dir=" + profile.string();
            // The flags of the machine's probe: without the background-network
            // ones Chromium keeps dialling out of a closed network.
            std::vector<std::string> a{kChromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                                       "--no-first-run", "--disable-background-networking",
                                       "--disable-component-update", "--disable-sync", "--hide-scrollbars",
                                       "--remote-debugging-pipe", win, dir, "about:blank"};
            std::vector<char*> argv;
            for (auto& s : a) argv.push_back(s.data());
            argv.push_back(nullptr);
            ::execv(kChromium, argv.data());
            ::_exit(127);
        }
        ::close(toChild[0]);
        ::close(fromChild[1]);
        out_ = toChild[1];
        in_ = fromChild[0];
        // The tab: a page target, attached in flat mode (session ids on messages).
        const json t = command("Target.createTarget", {{"url", "about:blank"}});
        const json a = command("Target.attachToTarget", {{"targetId", t.at("targetId")}, {"flatten", true}});
        session_ = a.at("sessionId").get<std::string>();
        for (const char* domain : {"Page.enable", "Runtime.enable", "Log.enable", "Network.enable"})
            command(domain, json::object(), session_);
    }
    ~Browser() {
        if (pid_ > 0) {
            try {
                send("Browser.close", json::object(), "");
            } catch (...) {
            }
            ::close(out_);
            for (int i = 0; i < 50; ++i) {
                int st = 0;
                if (::waitpid(pid_, &st, WNOHANG) == pid_) {
                    pid_ = -1;
                    break;
                }
                ::usleep(100000);
            }
            if (pid_ > 0) {
                ::kill(pid_, SIGKILL);
                ::waitpid(pid_, nullptr, 0);
            }
            ::close(in_);
        }
    }
    Browser(const Browser&) = delete;
    Browser& operator=(const Browser&) = delete;

    // Problems seen since the last navigate(): console errors and warnings,
    // exceptions, failed loads, each as one line.
    const std::vector<std::string>& problems() const { return problems_; }

    // Loads `url` and waits for its load event (throws after `seconds`).
    void navigate(const std::string& url, double seconds = 60) {
        problems_.clear();
        loaded_ = false;
        const json r = command("Page.navigate", {{"url", url}}, session_);
        if (r.contains("errorText")) problems_.push_back("navigation to " + url + " failed: " + r["errorText"].get<std::string>());
        const auto t0 = std::chrono::steady_clock::now();
        while (!loaded_) {
            if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > seconds)
                throw std::runtime_error("page " + url + " did not finish loading in " + std::to_string(seconds) + " s");
            handle(read(1000));
        }
    }

    // The value of a JavaScript expression in the page (JSON-serialisable).
    json evaluate(const std::string& expression) {
        const json r = command("Runtime.evaluate", {{"expression", expression}, {"returnByValue", true}}, session_);
        if (r.contains("exceptionDetails")) throw std::runtime_error("evaluate failed: " + r["exceptionDetails"].dump());
        return r.at("result").value("value", json());
    }

    // A PNG of the whole page (fullPage: beyond the window) to `file`.
    void screenshot(const std::filesystem::path& file, bool full_page = false) {
        json p = {{"format", "png"}};
        if (full_page) p["captureBeyondViewport"] = true;
        if (full_page) {
            const json m = command("Page.getLayoutMetrics", json::object(), session_);
            const auto& cs = m.at("cssContentSize");
            p["clip"] = {{"x", 0}, {"y", 0}, {"width", cs.at("width")}, {"height", cs.at("height")}, {"scale", 1}};
        }
        const json r = command("Page.captureScreenshot", p, session_);
        std::ofstream(file, std::ios::binary) << decodeBase64(r.at("data").get<std::string>());
    }

private:
    int send(const std::string& method, const json& params, const std::string& session) {
        json m = {{"id", ++id_}, {"method", method}, {"params", params}};
        if (!session.empty()) m["sessionId"] = session;
        std::string s = m.dump();
        s.push_back('\0');
        for (size_t done = 0; done < s.size();) {
            const ssize_t n = ::write(out_, s.data() + done, s.size() - done);
            if (n <= 0) throw std::runtime_error("chromium pipe closed while sending " + method);
            done += static_cast<size_t>(n);
        }
        return id_;
    }

    // The result of one command; events that arrive meanwhile are handled.
    json command(const std::string& method, const json& params, const std::string& session = "") {
        const int id = send(method, params, session);
        const auto t0 = std::chrono::steady_clock::now();
        for (;;) {
            if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > 60)
                throw std::runtime_error("chromium did not answer " + method + " in 60 s");
            const json m = read(1000);
            if (m.is_object() && m.value("id", -1) == id) {
                if (m.contains("error")) throw std::runtime_error(method + ": " + m["error"].dump());
                return m.value("result", json::object());
            }
            handle(m);
        }
    }

    // One message, or null after `ms` without one.
    json read(int ms) {
        for (;;) {
            const auto nul = buf_.find('\0');
            if (nul != std::string::npos) {
                const std::string msg = buf_.substr(0, nul);
                buf_.erase(0, nul + 1);
                return json::parse(msg);
            }
            pollfd p{in_, POLLIN, 0};
            if (::poll(&p, 1, ms) <= 0) return json();
            char chunk[65536];
            const ssize_t n = ::read(in_, chunk, sizeof chunk);
            if (n <= 0) throw std::runtime_error("chromium exited (pipe closed)");
            buf_.append(chunk, static_cast<size_t>(n));
        }
    }

    void handle(const json& m) {
        if (!m.is_object() || !m.contains("method")) return;
        const std::string method = m["method"];
        const json& p = m.value("params", json::object());
        if (method == "Page.loadEventFired") loaded_ = true;
        else if (method == "Runtime.exceptionThrown")
            problems_.push_back("exception: " + p.at("exceptionDetails").value("text", std::string("?")));
        else if (method == "Runtime.consoleAPICalled") {
            const std::string type = p.value("type", "");
            if (type == "error" || type == "warning" || type == "assert")
                problems_.push_back("console." + type + ": " + p.value("args", json::array()).dump());
        } else if (method == "Log.entryAdded") {
            const json& e = p.at("entry");
            const std::string level = e.value("level", "");
            if (level == "error" || level == "warning")
                problems_.push_back("log " + level + ": " + e.value("text", std::string()) + " " + e.value("url", std::string()));
        } else if (method == "Network.loadingFailed") {
            problems_.push_back("load failed: " + p.value("errorText", std::string()) + " (request " +
                                p.value("requestId", std::string()) + ")");
        }
    }

    static std::string decodeBase64(const std::string& in) {
        auto val = [](char c) -> int {
            if (c >= 'A' && c <= 'Z') return c - 'A';
            if (c >= 'a' && c <= 'z') return c - 'a' + 26;
            if (c >= '0' && c <= '9') return c - '0' + 52;
            if (c == '+') return 62;
            if (c == '/') return 63;
            return -1;
        };
        std::string out;
        int bits = 0;
        std::uint32_t acc = 0;  // at most 14 bits held: the ones not yet emitted
        for (char c : in) {
            const int v = val(c);
            if (v < 0) continue;
            acc = (acc << 6) | static_cast<std::uint32_t>(v);
            bits += 6;
            if (bits >= 8) {
                bits -= 8;
                out.push_back(static_cast<char>((acc >> bits) & 0xffu));
                acc &= (1u << bits) - 1u;
            }
        }
        return out;
    }

    pid_t pid_ = -1;
    int out_ = -1, in_ = -1, id_ = 0;
    std::string session_, buf_;
    bool loaded_ = false;
    std::vector<std::string> problems_;
};

}  // namespace neckval_test
