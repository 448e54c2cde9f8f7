#pragma once
// Runs the real volfocus-inbox binary (or a DICOM tool beside it) for the
// inbox's e2e tests: the inbox on 127.0.0.1, on a port the kernel picks
// (--port 0; it logs the port), with stdout and stderr in a log file the
// test polls for event lines. Every wait polls with a generous timeout
// instead of sleeping a fixed time.

#include "core/AtomicFile.h"

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

namespace volfocus::testing {

inline const std::string kInbox = VOLFOCUS_INBOX_BINARY;
inline constexpr std::chrono::seconds kGenerous{60};

inline std::string slurp(const std::filesystem::path& p) {
    auto text = readFile(p, 1 << 24);
    return text ? *text : std::string();
}

// Polls `done` every 20 ms until it is true or `timeout` has passed.
inline bool eventually(const std::function<bool()>& done, std::chrono::milliseconds timeout = kGenerous) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (!done()) {
        if (std::chrono::steady_clock::now() > end) return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return true;
}

// A command run through the shell to its end, with its output in `log`:
// the exit status.
inline int runTool(const std::string& command, const std::filesystem::path& log) {
    const int status = std::system((command + " > '" + log.string() + "' 2>&1").c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A child process, killed (SIGKILL) and reaped if still running when it goes.
class ChildProcess {
public:
    ChildProcess(const std::string& program, const std::vector<std::string>& args, std::filesystem::path log)
        : log_(std::move(log)) {
        pid_ = ::fork();
        if (pid_ != 0) return;
        if (!std::freopen(log_.c_str(), "a", stderr) || !std::freopen(log_.c_str(), "a", stdout)) std::_Exit(126);
        std::vector<char*> argv{const_cast<char*>(program.c_str())};
        for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        ::execvp(program.c_str(), argv.data());
        std::_Exit(127);
    }
    ~ChildProcess() {
        if (running()) stop(SIGKILL);
    }
    ChildProcess(const ChildProcess&) = delete;
    ChildProcess& operator=(const ChildProcess&) = delete;

    std::string log() const { return slurp(log_); }
    bool logged(const std::string& text) const { return log().find(text) != std::string::npos; }
    // How many lines of the log hold `text`.
    int count(const std::string& text) const {
        const std::string all = log();
        int n = 0;
        for (auto at = all.find(text); at != std::string::npos; at = all.find(text, at + 1)) ++n;
        return n;
    }
    bool waitFor(const std::string& text) const {
        return eventually([&] { return logged(text); });
    }
    // The port from "Listening on 127.0.0.1:PORT", or 0 if it never came.
    int port() const {
        int found = 0;
        eventually([&] {
            std::smatch m;
            const std::string all = log();
            if (std::regex_search(all, m, std::regex("Listening on 127\\.0\\.0\\.1:([0-9]+)"))) found = std::stoi(m[1]);
            return found != 0 || !const_cast<ChildProcess*>(this)->alive();
        });
        return found;
    }

    bool running() const { return pid_ > 0 && !waited_; }
    bool alive() {
        if (!running()) return false;
        int status = 0;
        if (::waitpid(pid_, &status, WNOHANG) != pid_) return true;
        waited_ = true;
        code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
        return false;
    }
    // The exit code, or -signal when a signal ended it.
    int wait() {
        if (running()) {
            int status = 0;
            ::waitpid(pid_, &status, 0);
            waited_ = true;
            code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
        }
        return code_;
    }
    int stop(int signal = SIGTERM) {
        if (running()) {
            ::kill(pid_, signal);
            int status = 0;
            ::waitpid(pid_, &status, 0);
            waited_ = true;
            code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
        }
        return code_;
    }

private:
    std::filesystem::path log_;
    pid_t pid_ = -1;
    bool waited_ = false;
    int code_ = -1;
};

}  // namespace volfocus::testing
