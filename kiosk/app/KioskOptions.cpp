#include "kiosk/app/KioskOptions.h"

#include "core/CommandLine.h"
#include "core/Format.h"

#include <string>

namespace volfocus::kiosk {

const char* const kKioskUsage =
    "usage: volfocus-kiosk [options]\n"
    "  --windowed WxH         a window of that size instead of fullscreen\n"
    "  --cases DIR            the case library (default $VOLFOCUS_CASES, else /var/lib/volfocus/cases)\n"
    "  --case ID              open this case at start (a library case, or phantom-tiny, -small, -full)\n"
    "  --state-dir DIR        persist the view (resume after a crash) and snapshots here\n"
    "  --outbox DIR           Send to PACS queues the view and its measurements here, for volfocus-outbox\n"
    "  --record FILE          record the session of the opened case\n"
    "  --play FILE            play a recorded session\n"
    "  --frames-out DIR       write every frame as PNG (headless; fixed 30 Hz clock)\n"
    "  --frames N             stop after N frames\n"
    "  --joystick-script FILE drive a virtual SDL joystick (tests)\n"
    "  --evdev-replay FILE    replay a recorded 3D-mouse stream (tests, demos)\n"
    "  --no-evdev             do not look for 3D mice in /dev/input\n"
    "  --kiosk                production mode: refuses to run as root\n"
    "  --allow-root           ... unless this is given (desks, tests)\n"
    "  --status FILE          write the machine state and scene after every frame (tests)\n"
    "  --timing               print frame times and input-to-swap latency (median, p95, max) at exit\n"
    "  --one-shot             draw the 3D view's full quality in one frame, not refined over frames (a baseline)\n"
    "  --refine-rows N        headless: refine the 3D view N rows' pixels a frame, to look at the frames while it "
    "refines\n"
    "  --resource-report N    every N frames (and at exit) log the live GL objects per kind, open file\n"
    "                         descriptors and resident memory: leaks show in the journal (soak test)\n"
    "  --debug-hang-after S   TEST ONLY: the render loop hangs for good S seconds after the start, so that\n"
    "                         a test sees the systemd watchdog pings stop (never in the service unit)\n";

Result<Options> parseOptions(int argc, char** argv) {
    Options o;
    CommandLine line(argc, argv);
    while (line.next()) {
        if (line.is("--windowed")) {
            const PixelSize size = line.size({64, 64}, {16384, 16384});
            o.width = size.width;
            o.height = size.height;
            o.fullscreen = false;
        } else if (line.is("--case")) o.openCase = line.value();
        else if (line.is("--cases")) o.cases = line.value();
        else if (line.is("--state-dir")) o.stateDir = line.value();
        else if (line.is("--outbox")) o.outbox = line.value();
        else if (line.is("--record")) o.record = line.value();
        else if (line.is("--play")) o.play = line.value();
        else if (line.is("--frames-out")) o.framesOut = line.value();
        else if (line.is("--joystick-script")) o.joystickScript = line.value();
        else if (line.is("--evdev-replay")) o.evdevReplay = line.value();
        else if (line.is("--status")) o.status = line.value();
        else if (line.is("--frames")) o.frames = static_cast<long>(line.integer(1));
        else if (line.is("--resource-report")) o.resourceReport = static_cast<long>(line.integer(1));
        else if (line.is("--debug-hang-after")) {
            o.debugHangAfterSeconds = line.number();
            if (!(o.debugHangAfterSeconds >= 0.0)) {
                line.reject(format("--debug-hang-after takes 0 or more seconds, not {}.", o.debugHangAfterSeconds));
            }
        } else if (line.is("--no-evdev")) o.evdev = false;
        else if (line.is("--kiosk")) o.kioskMode = true;
        else if (line.is("--timing")) o.timing = true;
        else if (line.is("--one-shot")) o.oneShot = true;
        else if (line.is("--refine-rows")) o.refineRows = static_cast<int>(line.integer(1, 1 << 16));
        else if (line.is("--allow-root")) o.allowRoot = true;
        else if (line.isHelp()) o.help = true;
        else line.unknown();
    }
    if (!line.ok()) return line.error();
    return o;
}

}  // namespace volfocus::kiosk
