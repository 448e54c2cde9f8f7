// volfocus-outbox: sends what the kiosk and volfocus-render wrote into the
// outbox (io/Outbox.h) to the PACS, by C-STORE, and keeps each object until
// the PACS has answered success (src/outbox/OutboxSender.h).
//
//   volfocus-outbox --outbox DIR --pacs TITLE@HOST:PORT --aet TITLE [--once] [--retry SECONDS]
//                   [--timeout SECONDS]
//
// Exit codes (sysexits.h): 0 stopped by SIGTERM or SIGINT, or with --once
// everything sent; 64 wrong command line; 73 the outbox cannot be made or
// read; 75 with --once, objects still waiting (the PACS could not take
// them); 70 internal error. Objects moved to failed/ do not change the code:
// the log names them.

#include "core/CommandLine.h"
#include "core/Format.h"
#include "core/ServiceProcess.h"
#include "outbox/OutboxSender.h"

#include <dcmtk/config/osconfig.h>
#include <dcmtk/oflog/oflog.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <iostream>
#include <string>
#include <thread>

namespace {

using namespace volfocus;
using namespace volfocus::outbox;

enum Exit : int {
    kOk = 0,
    kCantCreate = 73,
    kTempFail = 75,
};

constexpr const char* kUsageText =
    "usage: volfocus-outbox --outbox DIR --pacs TITLE@HOST:PORT --aet TITLE [--once] [--retry SECONDS]\n"
    "                       [--timeout SECONDS]\n"
    "Sends the DICOM objects in the outbox to the PACS (C-STORE); each stays until the PACS\n"
    "answers success, then moves to DIR/sent/; what the PACS refuses for good moves to\n"
    "DIR/failed/ with NAME.reason.txt.\n"
    "  --outbox DIR            the outbox (/var/lib/volfocus/outbox)\n"
    "  --pacs TITLE@HOST:PORT  the PACS's AE title, host and port\n"
    "  --aet TITLE             our AE title, which the PACS must know (1 to 16 characters)\n"
    "  --once                  one pass over the outbox, then exit\n"
    "  --retry SECONDS         first wait after the PACS could not take an object (10); each\n"
    "                          further failure doubles it, up to 32 times\n"
    "  --timeout SECONDS       for the connection, the association and each answer (30)\n"
    "Exit codes: 0 stopped by SIGTERM, or with --once everything sent; 64 wrong command line;\n"
    "73 outbox unusable; 75 with --once, objects still waiting; 70 internal error.\n";

void logEvent(std::string_view sentence) { std::cerr << "volfocus-outbox: " << sentence << std::endl; }

struct Options {
    SenderConfig sender;
    bool once = false;
    int retrySeconds = 10;
    bool help = false;
};

Result<Options> parseOptions(CommandLine& line) {
    Options o;
    std::string pacs;
    while (line.next()) {
        if (line.isHelp()) o.help = true;
        else if (line.is("--outbox")) o.sender.outbox = line.value();
        else if (line.is("--pacs")) pacs = line.value();
        else if (line.is("--aet")) o.sender.aeTitle = line.value();
        else if (line.is("--once")) o.once = true;
        else if (line.is("--retry")) o.retrySeconds = static_cast<int>(line.integer(1, 86400));
        else if (line.is("--timeout")) o.sender.timeoutSeconds = static_cast<int>(line.integer(1, 3600));
        else line.unknown();
    }
    if (!line.ok()) return line.error();
    if (o.help) return o;
    if (o.sender.outbox.empty() || pacs.empty()) return Error{"--outbox and --pacs are needed."};
    VOLFOCUS_TRY(o.sender.pacs, parsePacsAddress(pacs));
    if (!isAeTitle(o.sender.pacs.aeTitle))
        return Error{format("--pacs takes an AE title of 1 to 16 characters, not \"{}\".", o.sender.pacs.aeTitle)};
    if (!isAeTitle(o.sender.aeTitle))
        return Error{format("--aet takes an AE title of 1 to 16 characters, not \"{}\".", o.sender.aeTitle)};
    return o;
}

// Sleeps `seconds`, waking at once for SIGTERM.
void pause(const std::atomic<bool>& stop, int seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
    while (!stop.load() && std::chrono::steady_clock::now() < end)
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
}

int run(int argc, char** argv) {
    CommandLine line(argc, argv);
    auto options = parseOptions(line);
    if (!options) return usageError("volfocus-outbox", options.error().message, kUsageText);
    if (options->help) {
        std::cout << kUsageText;
        return kOk;
    }
    OFLog::configure(OFLogger::FATAL_LOG_LEVEL);
    const std::atomic<bool>& stop = stopOnTermOrInt();
    const Options& o = *options;
    logEvent(format("sending '{}' to {}@{}:{} as {}.", o.sender.outbox.string(), o.sender.pacs.aeTitle,
                    o.sender.pacs.host, o.sender.pacs.port, o.sender.aeTitle));
    int wait = o.retrySeconds;
    while (!stop.load()) {
        auto pass = sendOutbox(o.sender, logEvent);
        if (!pass) {
            logEvent(pass.error().message);
            if (o.once) return kCantCreate;
            pause(stop, wait);
            continue;
        }
        if (o.once) return pass->waiting > 0 ? kTempFail : kOk;
        if (pass->waiting > 0) {
            logEvent(format("next try in {} s.", wait));
            pause(stop, wait);
            wait = std::min(wait * 2, o.retrySeconds * 32);
        } else {
            wait = o.retrySeconds;
            pause(stop, 1);  // new objects are looked for every second
        }
    }
    logEvent("stopped.");
    return kOk;
}

}  // namespace

int main(int argc, char** argv) {
    return runLogged([&] { return run(argc, argv); }, logEvent);
}
