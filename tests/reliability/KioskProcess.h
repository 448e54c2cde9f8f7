#pragma once
// Runs the real volfocus-kiosk binary for the reliability tests: SDL's
// offscreen video driver (a GLES 3 context through EGL on Mesa llvmpipe),
// its stdout and stderr into a log file started afresh.

#include "support/ChildProcess.h"

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace volfocus::reliability {

using testing::ChildProcess;
using testing::slurp;

inline const std::string kKiosk = VOLFOCUS_KIOSK_BINARY;

// A fresh folder for one test under the temporary directory.
inline std::filesystem::path freshDir(const std::string& name) {
    const auto dir =
        std::filesystem::temp_directory_path() / ("volfocus-reliability-" + name + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

// Empties `log` (the child appends to it) and gives it back.
inline std::filesystem::path freshLog(const std::filesystem::path& log) {
    std::ofstream{log, std::ios::trunc};
    return log;
}

class KioskProcess : public ChildProcess {
public:
    KioskProcess(const std::vector<std::string>& args, const std::filesystem::path& log)
        : ChildProcess(kKiosk, args, freshLog(log), {{"SDL_VIDEODRIVER", "offscreen"}}) {}
};

// Runs to the end: the exit code.
inline int runKiosk(const std::vector<std::string>& args, const std::filesystem::path& log) {
    KioskProcess p(args, log);
    return p.wait();
}

}  // namespace volfocus::reliability
