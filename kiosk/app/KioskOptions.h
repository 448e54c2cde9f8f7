#pragma once
// The kiosk's command line: kKioskUsage lists it.

#include "core/Result.h"

#include <filesystem>
#include <optional>
#include <string>

namespace volfocus::kiosk {

struct Options {
    std::optional<std::filesystem::path> cases;  // the case library (io/CaseLibrary.h)
    bool fullscreen = true;
    int width = 1280, height = 720;
    std::string openCase;
    std::filesystem::path stateDir;
    // Send to PACS writes here (io/Outbox.h); volfocus-outbox sends from it.
    // Empty: the kiosk sends nothing, and says so.
    std::filesystem::path outbox;
    std::filesystem::path record, play, framesOut, joystickScript, evdevReplay, status;
    bool evdev = true;
    bool kioskMode = false, allowRoot = false, timing = false;
    // Benchmark baseline (bench/kiosk): the 3D view as before progressive
    // refinement, the full-quality picture in the one frame after the
    // motion and the fixed interactive level while moving.
    bool oneShot = false;
    // Headless (--frames-out): refine the 3D view this many rows a frame
    // instead of in the one frame after the motion, so that the frames
    // while it refines can be looked at; 0: in one frame.
    int refineRows = 0;
    long frames = -1;
    // Test only (tests/reliability/WatchdogE2ETest.cpp): after this many
    // seconds the render loop hangs for good, as a driver that never
    // returns would; systemd's watchdog must then see no more pings.
    double debugHangAfterSeconds = -1.0;
    long resourceReport = 0;  // every N frames a line of live GL objects, descriptors, memory; 0: never
    bool help = false;
};

extern const char* const kKioskUsage;

// A wrong command line is an Error naming the option and the text given.
Result<Options> parseOptions(int argc, char** argv);

}  // namespace volfocus::kiosk
