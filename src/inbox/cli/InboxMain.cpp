// volfocus-inbox: the theatre's DICOM node. The PACS or the scanner pushes a
// study to it (C-STORE) before the operation; each series that has settled
// becomes a case in the library the kiosk reads (src/inbox/InboxServer.h).
//
//   volfocus-inbox --port N --aet TITLE --allow CALLER[,CALLER...] --cases DIR --spool DIR
//                  [--settle SECONDS] [--max-association-mb N] [--max-series-mb N]
//                  [--min-free-mb N] [--bind ADDRESS] [--max-associations N]
//                  [--max-per-address N] [--request-timeout SECONDS] [--dimse-timeout SECONDS]
//
// Exit codes (sysexits.h): 0 stopped by SIGTERM or SIGINT, 64 wrong command
// line, 69 the port or the spool cannot be opened, 70 internal error.

#include "core/CommandLine.h"
#include "core/Format.h"
#include "core/ServiceProcess.h"
#include "inbox/InboxConfig.h"
#include "inbox/InboxLog.h"
#include "inbox/InboxServer.h"

#include <dcmtk/config/osconfig.h>
#include <dcmtk/oflog/oflog.h>

#include <atomic>
#include <iostream>
#include <string>

namespace {

using namespace volfocus;
using namespace volfocus::inbox;

enum Exit : int {
    kOk = 0,
    kUnavailable = 69,
    kSoftware = kExitSoftware,
};

constexpr const char* kUsageText =
    "usage: volfocus-inbox --port N --aet TITLE --allow CALLER[,CALLER...] --cases DIR --spool DIR\n"
    "                      [--settle SECONDS] [--max-association-mb N] [--max-series-mb N]\n"
    "                      [--min-free-mb N] [--bind ADDRESS] [--max-associations N]\n"
    "                      [--max-per-address N] [--request-timeout SECONDS] [--dimse-timeout SECONDS]\n"
    "A DICOM storage receiver (C-ECHO, C-STORE of CT, MR and secondary capture images).\n"
    "  --port N               TCP port (DICOM's registered 104 needs privileges; 11112 is usual; 0 any)\n"
    "  --aet TITLE            the called AE title the senders use (1 to 16 characters)\n"
    "  --allow A,B            calling AE titles accepted; any other is rejected at association\n"
    "  --cases DIR            the case library the kiosk reads (/var/lib/volfocus/cases)\n"
    "  --spool DIR            where objects wait until their series has settled\n"
    "  --settle SECONDS       quiet time after a series' last delivery before it is imported (30)\n"
    "  --max-association-mb N objects beyond N MB in one association are refused, and all of it (8192)\n"
    "  --max-series-mb N      a series beyond N MB is refused and discarded (4096)\n"
    "  --min-free-mb N        objects are refused while the spool or library has less free (2048)\n"
    "  --bind ADDRESS         the IPv4 address to listen on (0.0.0.0: all)\n"
    "  --max-associations N   associations served at once; a connection beyond is closed at once (8)\n"
    "  --max-per-address N    associations at once from one IPv4 address (4)\n"
    "  --request-timeout S    seconds a connection has to send its association request (5)\n"
    "  --dimse-timeout S      seconds an association may stop in the middle of a message (60)\n"
    "Exit codes: 0 stopped by SIGTERM, 64 wrong command line, 69 port or spool unavailable,\n"
    "70 internal error.\n";

std::vector<std::string> splitCallers(const std::string& text) {
    std::vector<std::string> callers;
    std::size_t start = 0;
    while (start <= text.size()) {
        const std::size_t comma = std::min(text.find(',', start), text.size());
        callers.push_back(text.substr(start, comma - start));
        start = comma + 1;
    }
    return callers;
}

Result<InboxConfig> parseOptions(CommandLine& line, bool& help) {
    InboxConfig c;
    bool port = false;
    std::string allow;
    while (line.next()) {
        if (line.isHelp()) help = true;
        else if (line.is("--port")) c.port = static_cast<int>(line.integer(0, 65535)), port = true;
        else if (line.is("--aet")) c.aeTitle = line.value();
        else if (line.is("--allow")) allow = line.value();
        else if (line.is("--cases")) c.cases = line.value();
        else if (line.is("--spool")) c.spool = line.value();
        else if (line.is("--settle")) c.settleSeconds = static_cast<int>(line.integer(0, 86400));
        else if (line.is("--max-association-mb")) c.limits.maxAssociationBytes = std::uint64_t(line.integer(1)) << 20;
        else if (line.is("--max-series-mb")) c.limits.maxSeriesBytes = std::uint64_t(line.integer(1)) << 20;
        else if (line.is("--min-free-mb")) c.limits.minFreeBytes = std::uint64_t(line.integer(0)) << 20;
        else if (line.is("--bind")) c.bindAddress = line.value();
        else if (line.is("--max-associations")) c.maxAssociations = static_cast<int>(line.integer(1, 1000));
        else if (line.is("--max-per-address")) c.maxAssociationsPerAddress = static_cast<int>(line.integer(1, 1000));
        else if (line.is("--request-timeout")) c.requestSeconds = static_cast<int>(line.integer(1, 3600));
        else if (line.is("--dimse-timeout")) c.dimseSeconds = static_cast<int>(line.integer(1, 3600));
        else line.unknown();
    }
    if (!line.ok()) return line.error();
    if (help) return c;
    if (!port) return Error{"--port is needed."};
    if (!isAeTitle(c.aeTitle))
        return Error{format("--aet takes an AE title of 1 to 16 characters, not \"{}\".", c.aeTitle)};
    for (const std::string& caller : splitCallers(allow)) {
        if (!isAeTitle(caller))
            return Error{format("--allow takes AE titles of 1 to 16 characters separated by commas; \"{}\" is not one.",
                                caller)};
        c.allowedCallers.push_back(caller);
    }
    if (c.cases.empty() || c.spool.empty()) return Error{"--cases and --spool are needed."};
    return c;
}

int run(int argc, char** argv) {
    CommandLine line(argc, argv);
    bool help = false;
    auto config = parseOptions(line, help);
    if (!config) return usageError("volfocus-inbox", config.error().message, kUsageText);
    if (help) {
        std::cout << kUsageText;
        return kOk;
    }
    // Every failure reaches the log as the inbox's own sentence; DCMTK's
    // logger, whose lines may quote a data set, only speaks when fatal.
    OFLog::configure(OFLogger::FATAL_LOG_LEVEL);
    const std::atomic<bool>& stop = stopOnTermOrInt();
    auto server = InboxServer::open(*config);
    if (!server) {
        logEvent(server.error().message);
        return kUnavailable;
    }
    auto ran = (*server)->run(stop);
    if (!ran) {
        logEvent(ran.error().message);
        return kSoftware;
    }
    return kOk;
}

}  // namespace

int main(int argc, char** argv) {
    return runLogged([&] { return run(argc, argv); }, logEvent);
}
