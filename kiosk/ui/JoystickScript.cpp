#include "kiosk/ui/JoystickScript.h"

#include "core/AtomicFile.h"
#include "core/Format.h"
#include "core/ParseNumber.h"
#include "core/TextWords.h"

namespace volfocus::ui {

Result<std::vector<JoystickScriptStep>> parseJoystickScript(std::string_view text, std::string_view source) {
    std::vector<JoystickScriptStep> steps;
    int n = 0;
    std::int64_t last = 0;
    for (std::string_view line : splitLines(text)) {
        ++n;
        line = line.substr(0, line.find('#'));
        const std::vector<std::string_view> words = splitWords(line);
        if (words.empty()) continue;
        JoystickScriptStep s;
        const auto time = parseWholeNumber<std::int64_t>(words[0]);
        if (!time) {
            return Error{volfocus::format("{} line {}: \"{}\" does not start with a time in ms.", source, n, line)};
        }
        s.timeMs = *time;
        // An axis or button step's index and value, each in its range.
        const auto indexAndValue = [&](int indices, int lowest, int highest) {
            if (words.size() < 4) return false;
            const auto index = parseWholeNumber<int>(words[2], 0, indices - 1);
            const auto value = parseWholeNumber<int>(words[3], lowest, highest);
            if (!index || !value) return false;
            s.index = *index;
            s.value = *value;
            return true;
        };
        const std::string_view kind = words.size() > 1 ? words[1] : std::string_view();
        bool ok = true;
        if (kind == "attach") s.kind = JoystickScriptStep::Kind::Attach;
        else if (kind == "detach") s.kind = JoystickScriptStep::Kind::Detach;
        else if (kind == "axis") {
            s.kind = JoystickScriptStep::Kind::Axis;
            ok = indexAndValue(2, -32768, 32767);
        } else if (kind == "button") {
            s.kind = JoystickScriptStep::Kind::Button;
            ok = indexAndValue(4, 0, 1);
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
    VOLFOCUS_TRY(auto text, readFile(path, std::size_t{16} << 20));
    return parseJoystickScript(text, path.string());
}

}  // namespace volfocus::ui
