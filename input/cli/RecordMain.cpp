// volfocus-evdev-record DEVICE FILE [SECONDS]: captures the raw event stream
// of an input device (e.g. a 3D mouse at /dev/input/event5) in the text
// format of input/EvdevRecording.h, so that tests replay a real device.

#include "core/AtomicFile.h"
#include "input/EvdevDevice.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

int main(int argc, char** argv) {
    using namespace volfocus::input;
    if (argc < 3 || argc > 4) {
        std::fprintf(stderr, "usage: volfocus-evdev-record DEVICE FILE [SECONDS]\n");
        return 2;
    }
    const double seconds = argc == 4 ? std::atof(argv[3]) : 10.0;
    if (!(seconds > 0.0)) {
        std::fprintf(stderr, "The duration \"%s\" is not a positive number of seconds.\n", argv[3]);
        return 2;
    }
    auto device = EvdevDevice::open(argv[1], true);
    if (!device) {
        std::fprintf(stderr, "%s\n", device.error().message.c_str());
        return 1;
    }
    EvdevRecording recording;
    recording.device = device->info();
    std::vector<RawEvent> events;
    const auto start = std::chrono::steady_clock::now();
    const auto startUs = std::chrono::duration_cast<std::chrono::microseconds>(start.time_since_epoch()).count();
    std::fprintf(stderr, "Recording \"%s\" for %.1f s ...\n", recording.device.name.c_str(), seconds);
    while (std::chrono::steady_clock::now() - start < std::chrono::duration<double>(seconds)) {
        events.clear();
        auto status = device->read(events);
        for (auto e : events) {
            e.timeUs = std::max<std::int64_t>(0, e.timeUs - startUs);
            recording.lines.push_back({EvdevRecordLine::Kind::Event, e});
        }
        if (!status) {
            std::fprintf(stderr, "%s\n", status.error().message.c_str());
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    auto written = volfocus::writeFileAtomically(argv[2], toText(recording));
    if (!written) {
        std::fprintf(stderr, "%s\n", written.error().message.c_str());
        return 1;
    }
    std::fprintf(stderr, "Wrote %zu events to %s.\n", recording.lines.size(), argv[2]);
    return 0;
}
