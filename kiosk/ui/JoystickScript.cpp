#include "kiosk/ui/JoystickScript.h"

#include "core/AtomicFile.h"
#include "core/Format.h"

#include <sstream>

namespace volfocus::ui {

Result<std::vector<JoystickScriptStep>> parseJoystickScript(std::string_view text, std::string_view source) {
    std::vector<JoystickScriptStep> steps;
    std::istringstream in{std::string(text)};
    std::string line;
    int n = 0;
    std::int64_t last = 0;
    while (std::getline(in, line)) {
        ++n;
        if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
        std::istringstream words(line);
        JoystickScriptStep s;
        std::string kind;
        if (!(words >> s.timeMs)) {
            if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
            return Error{volfocus::format("{} line {}: \"{}\" does not start with a time in ms.", source, n, line)};
        }
        words >> kind;
        bool ok = true;
        if (kind == "attach") s.kind = JoystickScriptStep::Kind::Attach;
        else if (kind == "detach") s.kind = JoystickScriptStep::Kind::Detach;
        else if (kind == "axis") {
            s.kind = JoystickScriptStep::Kind::Axis;
            ok = static_cast<bool>(words >> s.index >> s.value) && s.index >= 0 && s.index < 2 && s.value >= -32768 &&
                 s.value <= 32767;
        } else if (kind == "button") {
            s.kind = JoystickScriptStep::Kind::Button;
            ok = static_cast<bool>(words >> s.index >> s.value) && s.index >= 0 && s.index < 4 &&
                 (s.value == 0 || s.value == 1);
        } else ok = false;
        if (!ok || s.timeMs < last)
            return Error{volfocus::format("{} line {}: \"{}\" is not a step (attach, detach, axis 0-1 -32768..32767, "
                                          "button 0-3 0|1) at a time not before the last.",
                                          source, n, line)};
        last = s.timeMs;
        steps.push_back(s);
    }
    return steps;
}

Result<std::vector<JoystickScriptStep>> readJoystickScript(const std::filesystem::path& path) {
    auto text = readFile(path, std::size_t{16} << 20);
    if (!text) return text.error();
    return parseJoystickScript(*text, path.string());
}

}  // namespace volfocus::ui
