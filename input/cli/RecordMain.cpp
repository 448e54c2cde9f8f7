// volfocus-evdev-record DEVICE FILE [SECONDS]: captures the raw event stream
// of an input device (e.g. a 3D mouse at /dev/input/event5) in the text
// format of input/EvdevRecording.h, so that tests replay a real device.

#include "core/AtomicFile.h"
#include "core/CommandLine.h"
#include "core/Format.h"
#include "core/ParseNumber.h"
#include "input/EvdevDevice.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

namespace {

constexpr const char* kUsage = "usage: volfocus-evdev-record DEVICE FILE [SECONDS]   (10 seconds unless given)\n";

struct Options {
    std::string device, file;
    double seconds = 10.0;
    bool help = false;
};

volfocus::Result<Options> parseOptions(int argc, char** argv) {
    Options o;
    std::vector<std::string> positional;
    volfocus::CommandLine line(argc, argv);
    while (line.next()) {
        if (line.isHelp()) o.help = true;
        else if (line.isOption()) line.unknown();
        else positional.push_back(line.current());
    }
    if (!line.ok()) return line.error();
    if (o.help) return o;
    if (positional.size() < 2 || positional.size() > 3) {
        return volfocus::Error{
            volfocus::format("takes DEVICE, FILE and optionally SECONDS, not {} arguments.", positional.size())};
    }
    o.device = positional[0];
    o.file = positional[1];
    if (positional.size() == 3) {
        const volfocus::Result<double> seconds = volfocus::parseNumber(positional[2]);
        if (!seconds || !(*seconds > 0.0)) {
            return volfocus::Error{
                volfocus::format("The duration \"{}\" is not a positive number of seconds.", positional[2])};
        }
        o.seconds = *seconds;
    }
    return o;
}

}  // namespace

int main(int argc, char** argv) {
    using namespace volfocus::input;
    const auto options = parseOptions(argc, argv);
    if (!options) return volfocus::usageError("volfocus-evdev-record", options.error().message, kUsage);
    if (options->help) {
        std::fputs(kUsage, stdout);
        return 0;
    }
    const double seconds = options->seconds;
    auto device = EvdevDevice::open(options->device, true);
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
    auto written = volfocus::writeFileAtomically(options->file, toText(recording));
    if (!written) {
        std::fprintf(stderr, "%s\n", written.error().message.c_str());
        return 1;
    }
    std::fprintf(stderr, "Wrote %zu events to %s.\n", recording.lines.size(), options->file.c_str());
    return 0;
}
