#pragma once
// Real processes for the e2e tests: the product's binaries and the tools
// beside them (storescu, Orthanc, curl, systemd-analyze), each started and
// stopped by the test itself. A child's stdout and stderr go to a log file
// the test reads; every wait polls with a generous timeout instead of
// sleeping a fixed time.

#include "core/AtomicFile.h"

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

namespace volfocus::testing {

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

// A shell command run to its end: its exit code (-1 when a signal ended it)
// and what it wrote to stdout and stderr.
struct CommandRun {
    int exitCode = -1;
    std::string output;
};
inline CommandRun runCommand(const std::string& command) {
    CommandRun r;
    FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
    if (pipe == nullptr) return r;
    char buffer[512];
    while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) r.output += buffer;
    const int status = ::pclose(pipe);
    r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

// A shell command run to its end, with its output in `log` for the test to
// read or show: the exit code.
inline int runTool(const std::string& command, const std::filesystem::path& log) {
    const CommandRun run = runCommand(command);
    std::ofstream(log) << run.output;
    return run.exitCode;
}

// A child process with its output appended to `log`, killed (SIGKILL) and
// reaped if still running when it goes. `environment` is set in the child
// only.
class ChildProcess {
public:
    using Environment = std::vector<std::pair<std::string, std::string>>;

    ChildProcess(const std::string& program, const std::vector<std::string>& args, std::filesystem::path log,
                 const Environment& environment = {})
        : log_(std::move(log)) {
        pid_ = ::fork();
        if (pid_ != 0) return;
        for (const auto& [name, value] : environment) ::setenv(name.c_str(), value.c_str(), 1);
        // Both appending: stdout at its own offset would overwrite what
        // stderr wrote before it.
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

    pid_t pid() const { return pid_; }
    std::string log() const { return slurp(log_); }
    bool logged(const std::string& text) const { return log().find(text) != std::string::npos; }
    // How many times the log holds `text`.
    int count(const std::string& text) const {
        const std::string all = log();
        int n = 0;
        for (auto at = all.find(text); at != std::string::npos; at = all.find(text, at + 1)) ++n;
        return n;
    }
    bool waitFor(const std::string& text) const {
        return eventually([&] { return logged(text); });
    }

    bool running() const { return pid_ > 0 && !waited_; }
    // Still running; reaps it once it has ended.
    bool alive() {
        if (!running()) return false;
        int status = 0;
        if (::waitpid(pid_, &status, WNOHANG) != pid_) return true;
        reaped(status);
        return false;
    }
    // The exit code, or -signal when a signal ended it.
    int wait() {
        if (running()) {
            int status = 0;
            ::waitpid(pid_, &status, 0);
            reaped(status);
        }
        return code_;
    }
    // Sends `signal` and waits for the end: the exit code, or -signal.
    int stop(int signal = SIGTERM) {
        if (running()) ::kill(pid_, signal);
        return wait();
    }

private:
    void reaped(int status) {
        waited_ = true;
        code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
    }

    std::filesystem::path log_;
    pid_t pid_ = -1;
    bool waited_ = false;
    int code_ = -1;
};

}  // namespace volfocus::testing
