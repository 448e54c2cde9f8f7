#pragma once
// Runs the real volfocus-kiosk binary for the reliability tests: SDL's
// offscreen video driver (a GLES 3 context through EGL on Mesa llvmpipe),
// no evdev scan, stdout and stderr into a log file.

#include "core/AtomicFile.h"

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

namespace volfocus::reliability {

inline const std::string kKiosk = VOLFOCUS_KIOSK_BINARY;

inline std::string slurp(const std::filesystem::path& p) {
    auto text = readFile(p, 1 << 24);
    return text ? *text : std::string();
}

// A fresh folder for one test under the temporary directory.
inline std::filesystem::path freshDir(const std::string& name) {
    const auto dir =
        std::filesystem::temp_directory_path() / ("volfocus-reliability-" + name + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

class KioskProcess {
public:
    KioskProcess(const std::vector<std::string>& args, const std::filesystem::path& log) {
        pid_ = ::fork();
        if (pid_ != 0) return;
        ::setenv("SDL_VIDEODRIVER", "offscreen", 1);
        // Both appending: stdout at its own offset would overwrite what
        // stderr wrote before it.
        std::FILE* created = std::fopen(log.c_str(), "w");
        if (!created || std::fclose(created) != 0) std::_Exit(126);
        if (!std::freopen(log.c_str(), "a", stdout) || !std::freopen(log.c_str(), "a", stderr)) std::_Exit(126);
        std::vector<char*> argv{const_cast<char*>(kKiosk.c_str())};
        for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        ::execv(kKiosk.c_str(), argv.data());
        std::_Exit(127);
    }
    ~KioskProcess() {
        if (running()) kill(SIGKILL);
    }
    KioskProcess(const KioskProcess&) = delete;
    KioskProcess& operator=(const KioskProcess&) = delete;

    pid_t pid() const { return pid_; }
    bool running() const { return pid_ > 0 && !waited_; }

    void kill(int signal) {
        if (running()) ::kill(pid_, signal);
        wait();
    }
    // The exit code, or -signal when it was killed.
    int wait() {
        if (pid_ > 0 && !waited_) {
            int status = 0;
            ::waitpid(pid_, &status, 0);
            waited_ = true;
            code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
        }
        return code_;
    }
    // True when the process has ended (and reaps it).
    bool ended() {
        if (!running()) return true;
        int status = 0;
        if (::waitpid(pid_, &status, WNOHANG) != pid_) return false;
        waited_ = true;
        code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
        return true;
    }

private:
    pid_t pid_ = -1;
    bool waited_ = false;
    int code_ = -1;
};

// Runs to the end: the exit code.
inline int runKiosk(const std::vector<std::string>& args, const std::filesystem::path& log) {
    KioskProcess p(args, log);
    return p.wait();
}

}  // namespace volfocus::reliability
