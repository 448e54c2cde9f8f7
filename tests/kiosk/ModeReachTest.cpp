// The reach table: for every device class, the fewest presses from every
// mode to every mode and to every one-step action, found by a breadth-first
// search over the real state machine (no window) driven through the
// devices' own InputEvents. A press is a tap or a hold of a button, a
// direction of the stick, the puck or the arrow keys pushed and let go, or a
// click. A gloved hand through a sterile bag feels for each of them, so
// none may be more than three away; the README's kiosk section prints the
// table this search finds.
#include "SmallPhantomCase.h"
#include "UiTestSupport.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

using namespace volfocus;
using namespace volfocus::ui;
using namespace volfocus::ui::test;

namespace {

constexpr int kMostPresses = 3;
constexpr int kSearchDepth = kMostPresses + 2;  // deep enough to say by how much a target is over
constexpr std::array kDevices = {Device::Mouse, Device::Joystick, Device::SpaceMouse, Device::Keyboard};

// The one-step actions, each known by the command it gives.
struct Action {
    const char* name;
    CommandKind command;
};
constexpr std::array kActions = {Action{"Effects off and on", CommandKind::ToggleEffects},
                                 Action{"Reset (held)", CommandKind::Reset},
                                 Action{"Focus here", CommandKind::FocusHere}};
constexpr int kTargetCount = kModeCount + static_cast<int>(kActions.size());
std::string targetName(int t) {
    return t < kModeCount ? toString(static_cast<Mode>(t)) : kActions[t - kModeCount].name;
}

struct Press {
    std::string name;
    std::function<void(Driver&)> act;
};

// Every press `device` can make now, except the held close, which leaves
// the case.
std::vector<Press> pressesOf(Device device, const UiMachine& m) {
    std::vector<Press> out;
    if (device == Device::Mouse) {
        for (const ScreenButton& b : m.layout().buttons) {
            if (b.kind == ButtonKind::Close) continue;
            if (b.kind == ButtonKind::Reset) {
                out.push_back({"hold Reset", [](Driver& d) { d.holdReset(kHoldSeconds + 0.1); }});
                continue;
            }
            const glm::dvec2 at = b.rect.centre();
            out.push_back({"click button", [at](Driver& d) { d.click(at); }});
        }
        if (const auto& volume = m.layout().panes[static_cast<std::size_t>(Pane::Volume)]) {
            const glm::dvec2 at = volume->centre();
            out.push_back({"click the 3D view", [at](Driver& d) { d.click(at); }});
        }
        return out;
    }
    const int buttons = device == Device::SpaceMouse ? 2 : 4;
    for (int b = 0; b < buttons; ++b) out.push_back({"tap " + std::to_string(b), [b](Driver& d) { d.tapButton(b); }});
    out.push_back({"hold 0", [](Driver& d) { d.holdReset(kHoldSeconds + 0.1); }});
    for (int dir = 0; dir < kDirectionCount; ++dir)
        out.push_back({std::string("push ") + toString(static_cast<Direction>(dir)),
                       [dir](Driver& d) { d.push(static_cast<Direction>(dir)); }});
    return out;
}

// What distinguishes one place in the navigation from another.
auto placeOf(const UiMachine& m) {
    const ModeMenu& menu = m.modeMenu();
    return std::tuple(m.mode(), menu.open, menu.group ? static_cast<int>(*menu.group) : -1);
}

// The small phantom open, every effect on (so that switching them off is a
// change), in `mode`.
UiMachine machineIn(Mode mode) {
    UiMachine m(testCases(), 1920, 1080);
    Driver d(m, Device::Mouse);
    openSmallPhantom(m, d);
    m.scene().effects.mapping.kind = MappingKind::Bifocal;
    m.scene().effects.attenuation.mode = AttenuationMode::Viewpoint;
    m.scene().effects.highlight.enabled = true;
    d.click(d.toolbarButton(ButtonKind::Mode, mode).rect.centre());
    EXPECT_EQ(m.mode(), mode);
    m.takeCommands();
    return m;
}

// The fewest presses from `start` to every target (kSearchDepth + 1: not
// within the search).
std::array<int, kTargetCount> reachFrom(Mode start, Device device) {
    std::array<int, kTargetCount> reach;
    reach.fill(kSearchDepth + 1);
    reach[static_cast<std::size_t>(start)] = 0;
    std::vector<UiMachine> level{machineIn(start)};
    std::map<decltype(placeOf(level[0])), int> seen{{placeOf(level[0]), 0}};
    for (int depth = 1; depth <= kSearchDepth && !level.empty(); ++depth) {
        std::vector<UiMachine> next;
        for (const UiMachine& from : level) {
            for (const Press& press : pressesOf(device, from)) {
                UiMachine m = from;
                Driver d(m, device);
                press.act(d);
                const std::vector<Command> commands = m.takeCommands();
                for (std::size_t a = 0; a < kActions.size(); ++a) {
                    const bool given = std::any_of(commands.begin(), commands.end(),
                                                   [&](const Command& c) { return c.kind == kActions[a].command; });
                    int& r = reach[static_cast<std::size_t>(kModeCount) + a];
                    if (given) r = std::min(r, depth);
                }
                if (m.state() != State::Explore) continue;
                if (!m.modeMenu().open) {
                    int& r = reach[static_cast<std::size_t>(m.mode())];
                    r = std::min(r, depth);
                }
                if (seen.emplace(placeOf(m), depth).second) next.push_back(std::move(m));
            }
        }
        level = std::move(next);
    }
    return reach;
}

// Per device class, per target: the most presses from any mode.
using ReachTable = std::array<std::array<int, kTargetCount>, kDevices.size()>;

const ReachTable& reachTable() {
    static const ReachTable table = [] {
        ReachTable t{};
        for (std::size_t d = 0; d < kDevices.size(); ++d)
            for (int start = 0; start < kModeCount; ++start) {
                const auto reach = reachFrom(static_cast<Mode>(start), kDevices[d]);
                for (int target = 0; target < kTargetCount; ++target)
                    t[d][static_cast<std::size_t>(target)] =
                        std::max(t[d][static_cast<std::size_t>(target)], reach[static_cast<std::size_t>(target)]);
            }
        return t;
    }();
    return table;
}

// The table as the README prints it: the modes in the menu's order, then
// the one-step actions.
std::string markdown(const ReachTable& t) {
    std::ostringstream out;
    out << "| from any mode, at most this many presses to | mouse | joystick | 3D mouse | keyboard |\n";
    out << "|---|---|---|---|---|\n";
    auto row = [&](int target, const std::string& name) {
        out << "| " << name;
        for (std::size_t d = 0; d < kDevices.size(); ++d) {
            const int n = t[d][static_cast<std::size_t>(target)];
            out << " | " << (n > kSearchDepth ? "more than " + std::to_string(kSearchDepth) : std::to_string(n));
        }
        out << " |\n";
    };
    for (const ModeGroup& group : modeGroups())
        for (const auto& mode : group.modes)
            if (mode) row(static_cast<int>(*mode), std::string(group.name) + ": " + toString(*mode));
    for (std::size_t a = 0; a < kActions.size(); ++a) row(kModeCount + static_cast<int>(a), kActions[a].name);
    return out.str();
}

}  // namespace

TEST(ModeReachTest, EveryModeSitsInOneSlotOfTheMenu) {
    std::array<int, kModeCount> slots{};
    for (const ModeGroup& group : modeGroups())
        for (const auto& mode : group.modes)
            if (mode) ++slots[static_cast<std::size_t>(*mode)];
    for (int m = 0; m < kModeCount; ++m)
        EXPECT_EQ(slots[static_cast<std::size_t>(m)], 1) << toString(static_cast<Mode>(m));
}

TEST(ModeReachTest, EveryModeWithinThreePresses) {
    const ReachTable& t = reachTable();
    for (std::size_t d = 0; d < kDevices.size(); ++d)
        for (int target = 0; target < kTargetCount; ++target)
            EXPECT_LE(t[d][static_cast<std::size_t>(target)], kMostPresses)
                << targetName(target) << " with the " << toString(kDevices[d]);
    std::printf("%s", markdown(t).c_str());
}

TEST(ModeReachTest, TheReadmePrintsTheTableTheSearchFinds) {
    std::ifstream in(std::filesystem::path(VOLFOCUS_SOURCE_DIR) / "README.md");
    std::stringstream readme;
    readme << in.rdbuf();
    const std::string table = markdown(reachTable());
    EXPECT_NE(readme.str().find(table), std::string::npos) << "README.md should print the reach table:\n" << table;
}
