#include "kiosk/ui/SessionFile.h"

#include "core/AtomicFile.h"
#include "core/Format.h"
#include "core/ParseNumber.h"

#include <sstream>

namespace volfocus::ui {

int Session::frameCount() const {
    int n = 0;
    for (const auto& l : lines) n += l.tick ? 1 : 0;
    return n;
}

std::string toText(const Session& session) {
    std::string out = volfocus::format("volfocus-session {}\ncase ", session.uiVersion) + session.caseId + "\nview\n" +
                      session.initialView;
    if (!session.initialView.empty() && session.initialView.back() != '\n') out += "\n";
    out += "end\n";
    for (const auto& l : session.lines) {
        if (l.tick) out += volfocus::format("tick {}\n", l.dtUs);
        else out += "input " + input::toText(l.event) + "\n";
    }
    return out;
}

Result<Session> parseSession(std::string_view text, std::string_view source) {
    Session s;
    std::istringstream in{std::string(text)};
    std::string line;
    int n = 0;
    bool inView = false, sawView = false;
    auto fail = [&](std::string_view why) { return Error{volfocus::format("{} line {}: {}.", source, n, why)}; };
    while (std::getline(in, line)) {
        ++n;
        if (n == 1) {
            const bool header = line.rfind("volfocus-session ", 0) == 0;
            const auto version = parseWholeNumber<int>(header ? line.substr(17) : "", 1, kUiVersion);
            if (!version)
                return fail(volfocus::format(
                    "a session starts with \"volfocus-session N\", N the UI version it was recorded with (1 to {})",
                    kUiVersion));
            s.uiVersion = *version;
            continue;
        }
        if (inView) {
            if (line == "end") inView = false;
            else s.initialView += line + "\n";
            continue;
        }
        if (line.empty() || line[0] == '#') continue;
        if (line.rfind("case ", 0) == 0) {
            s.caseId = line.substr(5);
        } else if (line == "view") {
            inView = sawView = true;
        } else if (line.rfind("tick ", 0) == 0) {
            SessionLine l;
            l.tick = true;
            const std::string v = line.substr(5);
            const auto dtUs = parseWholeNumber<std::int64_t>(v, 0, 10'000'000);
            if (!dtUs)
                return fail(volfocus::format("the tick \"{}\" is not a frame time in microseconds (0 to 10 s)", v));
            l.dtUs = *dtUs;
            s.lines.push_back(l);
        } else if (line.rfind("input ", 0) == 0) {
            auto e = input::parseInputEvent(line.substr(6));
            if (!e) return fail(e.error().message);
            SessionLine l;
            l.event = *e;
            s.lines.push_back(l);
        } else {
            return fail(volfocus::format("\"{}\" is not a session line (case, view, tick, input)", line));
        }
    }
    if (n == 0)
        return Error{
            volfocus::format("{} is empty; a session starts with \"volfocus-session {}\".", source, kUiVersion)};
    if (inView) return fail("the view has no \"end\"");
    if (s.caseId.empty()) return Error{volfocus::format("{} names no case (\"case <id>\").", source)};
    if (!sawView) return Error{volfocus::format("{} has no starting view (\"view\" ... \"end\").", source)};
    return s;
}

Result<Session> readSession(const std::filesystem::path& path) {
    VOLFOCUS_TRY(auto text, readFile(path, std::size_t{512} << 20));
    return parseSession(text, path.string());
}

}  // namespace volfocus::ui
