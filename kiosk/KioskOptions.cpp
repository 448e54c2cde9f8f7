#include "kiosk/KioskOptions.h"

#include <cstdio>
#include <cstdlib>
#include <string>

namespace volfocus::kiosk {

std::optional<Options> parseOptions(int argc, char** argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&]() -> std::optional<std::string> {
            if (i + 1 >= argc) {
                std::fprintf(stderr, "volfocus-kiosk: %s needs a value.\n", a.c_str());
                return std::nullopt;
            }
            return std::string(argv[++i]);
        };
        std::optional<std::string> v;
        if (a == "--windowed") {
            if (!(v = value())) return std::nullopt;
            if (std::sscanf(v->c_str(), "%dx%d", &o.width, &o.height) != 2 || o.width < 64 || o.height < 64 ||
                o.width > 16384 || o.height > 16384) {
                std::fprintf(stderr, "volfocus-kiosk: --windowed takes WIDTHxHEIGHT (64 to 16384), not \"%s\".\n",
                             v->c_str());
                return std::nullopt;
            }
            o.fullscreen = false;
        } else if (a == "--case") { if (!(v = value())) return std::nullopt; o.openCase = *v; }
        else if (a == "--cases") { if (!(v = value())) return std::nullopt; o.cases = *v; }
        else if (a == "--state-dir") { if (!(v = value())) return std::nullopt; o.stateDir = *v; }
        else if (a == "--record") { if (!(v = value())) return std::nullopt; o.record = *v; }
        else if (a == "--play") { if (!(v = value())) return std::nullopt; o.play = *v; }
        else if (a == "--frames-out") { if (!(v = value())) return std::nullopt; o.framesOut = *v; }
        else if (a == "--joystick-script") { if (!(v = value())) return std::nullopt; o.joystickScript = *v; }
        else if (a == "--evdev-replay") { if (!(v = value())) return std::nullopt; o.evdevReplay = *v; }
        else if (a == "--status") { if (!(v = value())) return std::nullopt; o.status = *v; }
        else if (a == "--frames") {
            if (!(v = value())) return std::nullopt;
            o.frames = std::strtol(v->c_str(), nullptr, 10);
            if (o.frames <= 0) {
                std::fprintf(stderr, "volfocus-kiosk: --frames takes a positive count, not \"%s\".\n", v->c_str());
                return std::nullopt;
            }
        } else if (a == "--resource-report") {
            if (!(v = value())) return std::nullopt;
            o.resourceReport = std::strtol(v->c_str(), nullptr, 10);
            if (o.resourceReport <= 0) {
                std::fprintf(stderr, "volfocus-kiosk: --resource-report takes a positive frame count, not \"%s\".\n",
                             v->c_str());
                return std::nullopt;
            }
        } else if (a == "--debug-hang-after") {
            if (!(v = value())) return std::nullopt;
            char* end = nullptr;
            o.debugHangAfterSeconds = std::strtod(v->c_str(), &end);
            if (end == v->c_str() || *end != '\0' || !(o.debugHangAfterSeconds >= 0.0)) {
                std::fprintf(stderr, "volfocus-kiosk: --debug-hang-after takes seconds (0 or more), not \"%s\".\n",
                             v->c_str());
                return std::nullopt;
            }
        } else if (a == "--no-evdev") o.evdev = false;
        else if (a == "--kiosk") o.kioskMode = true;
        else if (a == "--timing") o.timing = true;
        else if (a == "--allow-root") o.allowRoot = true;
        else {
            std::fprintf(stderr, "volfocus-kiosk: unknown option \"%s\" (see the comment at the top of KioskMain.cpp).\n",
                         a.c_str());
            return std::nullopt;
        }
    }
    return o;
}

// The built-in cases until the case library (src/io) lands: the CTA phantom.
} // namespace volfocus::kiosk
