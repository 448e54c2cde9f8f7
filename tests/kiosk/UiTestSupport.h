#pragma once
// Drives the UI machine the way each device class would: through real
// InputEvents, the DeviceBinding and the frame clock (Tick).

#include "input/InputEvent.h"
#include "kiosk/ui/DeviceBinding.h"
#include "kiosk/ui/UiMachine.h"

#include <glm/vec3.hpp>

#include <glm/common.hpp>

#include <cmath>
#include <functional>

namespace volfocus::ui::test {

inline VolumeGeometry testGeometry() {
    return makeAxisAlignedGeometry({128, 128, 96}, {230.0 / 128, 230.0 / 128, 128.0 / 96},
                                   glm::dvec3(-115.0, -115.0, -64.0));
}

inline FocusRegion testFocus() {
    FocusRegion f;
    f.centreMm = {125.0, 110.0, 70.0};
    f.halfSizeMm = glm::dvec3(15.0);
    return f;
}

inline std::vector<CaseTile> testCases() {
    return {
        {"phantom", "PHANTOM^CTA", "VF0001", "20260101", "CTA head", false, "", true, "", false, {}},
        {"broken", "DOE^JANE", "VF0002", "20260102", "CTA head", true, "volume.raw is missing", false, "", false, {}}};
}

// A CT case: its preset, a body mask, the body a box inside the volume (the
// table below it), framed for the 3D pane of a 1920 x 1080 screen.
inline CaseLook testLook() {
    CaseLook look;
    look.preset = "ct-angio";
    look.bodyMask = true;
    look.bodyBox = std::pair{glm::ivec3(20, 16, 10), glm::ivec3(107, 100, 90)};
    return look;
}

inline Scene loadedScene(const std::string& id = "phantom", int width = 1920, int height = 1080) {
    return makeScene(id, testGeometry(), testFocus(), testLook(), volumePaneAspect(width, height, Layout{}));
}

enum class Device { Mouse, Joystick, SpaceMouse, Keyboard };
inline const char* toString(Device d) {
    constexpr const char* names[] = {"mouse", "joystick", "spacemouse", "keyboard"};
    return names[static_cast<int>(d)];
}

// The desk keyboard's keys (SDL keycodes, as kiosk/ui/DeviceBinding.cpp):
// Return, Tab, Backspace and 'p' are the joystick's buttons 0 to 3.
inline constexpr int kKeyOfButton[] = {'\r', '\t', '\b', 'p'};
inline constexpr int kKeyRight = 0x4000004F, kKeyLeft = 0x40000050, kKeyDown = 0x40000051, kKeyUp = 0x40000052;

class Driver {
public:
    Driver(UiMachine& machine, Device device) : m_(machine), device_(device) {}

    Device device() const { return device_; }

    void input(const input::InputEvent& e, bool replayed = false) {
        std::vector<UiEvent> events;
        binding_.translate(e, replayed, events);
        for (const auto& u : events) m_.handle(u);
    }
    void tick(double seconds, double frame = 1.0 / 30.0) {
        for (double t = 0; t < seconds - 1e-9; t += frame) {
            UiEvent u;
            u.kind = EventKind::Tick;
            u.dt = frame;
            m_.handle(u);
        }
    }
    void button(int index, bool pressed) {
        if (device_ == Device::Keyboard) {
            key(kKeyOfButton[index], pressed);
            return;
        }
        input::InputEvent e;
        e.type = input::InputType::Button;
        e.device = device_ == Device::SpaceMouse ? input::DeviceClass::SpaceMouse : input::DeviceClass::Joystick;
        e.button = index;
        e.pressed = pressed;
        input(e);
    }
    void key(int code, bool pressed) {
        input::InputEvent e;
        e.type = input::InputType::Key;
        e.device = input::DeviceClass::Keyboard;
        e.button = code;
        e.pressed = pressed;
        input(e);
    }
    void tapButton(int index) {
        button(index, true);
        tick(0.1);
        button(index, false);
    }
    void holdButton(int index, double seconds) {
        button(index, true);
        tick(seconds);
        button(index, false);
    }
    void click(glm::dvec2 p, int which = 0) {
        pointer(p, which, true);
        pointer(p, which, false);
    }
    void pointer(glm::dvec2 p, int which, bool pressed) {
        input::InputEvent e;
        e.type = input::InputType::PointerButton;
        e.button = which;
        e.pressed = pressed;
        e.x = p.x;
        e.y = p.y;
        input(e);
    }
    void drag(glm::dvec2 from, glm::dvec2 delta, int which = 0, int steps = 5) {
        pointer(from, which, true);
        glm::dvec2 p = from;
        for (int i = 0; i < steps; ++i) {
            input::InputEvent e;
            e.type = input::InputType::PointerMove;
            e.dx = delta.x / steps;
            e.dy = delta.y / steps;
            p += glm::dvec2(e.dx, e.dy);
            e.x = p.x;
            e.y = p.y;
            input(e);
        }
        pointer(p, which, false);
    }
    void wheel(glm::dvec2 p, double notches) {
        input::InputEvent e;
        e.type = input::InputType::Wheel;
        e.x = p.x;
        e.y = p.y;
        e.dy = notches;
        input(e);
    }
    void axes(const std::array<double, 6>& values) {
        input::InputEvent e;
        e.type = input::InputType::Axes;
        e.device = device_ == Device::SpaceMouse ? input::DeviceClass::SpaceMouse : input::DeviceClass::Joystick;
        e.axes = values;
        input(e);
    }

    // The stick or the puck pushed towards `target` until `cursor()` (window
    // pixels) is on it: rate control, slower as it comes near, as a hand does it.
    void steer(const std::function<glm::dvec2()>& cursor, glm::dvec2 target) {
        for (int frame = 0; frame < 600; ++frame) {
            const glm::dvec2 off = target - cursor();
            if (std::abs(off.x) < 0.5 && std::abs(off.y) < 0.5) break;
            const glm::dvec2 v = glm::clamp(off / 20.0, -1.0, 1.0);
            if (device_ == Device::Joystick) axes({v.x, v.y, 0, 0, 0, 0});  // stick y grows down
            else axes({v.x, 0, v.y, 0, 0, 0});                              // puck: tz > 0 pushes down
            tick(1.0 / 30.0);
        }
        axes({});
    }
    // A point given at `target` the device's way: the mouse clicks there;
    // the stick or the puck steers the cursor there and the option takes it.
    void pointAt(const std::function<glm::dvec2()>& cursor, glm::dvec2 target) {
        if (device_ == Device::Mouse) {
            click(target);
            return;
        }
        steer(cursor, target);
        tapButton(1);
    }

    const ScreenButton& toolbarButton(ButtonKind kind, Mode mode = Mode::Rotate) const {
        for (const auto& b : m_.layout().buttons)
            if (b.kind == kind && (kind != ButtonKind::Mode || b.mode == mode)) return b;
        throw std::runtime_error("no such button");
    }
    Rect pane(Pane p) const { return m_.layout().panes[static_cast<std::size_t>(p)].value(); }

    // The logical steps, as this device does them.
    void selectMode(Mode mode) {
        if (device_ == Device::Mouse) {
            click(toolbarButton(ButtonKind::Mode, mode).rect.centre());
            return;
        }
        if (m_.mode() == mode) return;
        const MenuPlace place = menuPlace(mode);
        tapButton(0);  // the mode menu
        push(place.group);
        push(place.slot);
    }
    // One choice in the mode menu: the stick, the puck or an arrow key
    // pushed that way and let go, or a click on the item.
    void push(Direction d) {
        const glm::dvec2 v = d == Direction::Up      ? glm::dvec2(0, 1)
                             : d == Direction::Right ? glm::dvec2(1, 0)
                             : d == Direction::Down  ? glm::dvec2(0, -1)
                                                     : glm::dvec2(-1, 0);
        switch (device_) {
        case Device::Mouse:
            for (const MenuItem& item : m_.modeMenuLayout().items)
                if (item.direction == d) click(item.rect.centre());
            return;
        case Device::Joystick: axes({v.x, -v.y, 0, 0, 0, 0}); break;    // SDL's stick y grows downwards
        case Device::SpaceMouse: axes({v.x, 0, -v.y, 0, 0, 0}); break;  // lifted is tz < 0
        case Device::Keyboard: {
            constexpr int arrows[] = {kKeyUp, kKeyRight, kKeyDown, kKeyLeft};
            key(arrows[static_cast<int>(d)], true);
            tick(0.1);
            key(arrows[static_cast<int>(d)], false);
            tick(0.1);
            return;
        }
        }
        tick(0.1);
        axes({});
        tick(0.1);
    }
    void option() {
        if (device_ == Device::Mouse) click(toolbarButton(ButtonKind::Option).rect.centre());
        else tapButton(1);
    }
    // The mode's two parameters pushed in direction (x, y) for a second.
    void params(double x, double y) {
        switch (device_) {
        case Device::Mouse: {
            const Pane p = m_.scene().layout.active;
            const Rect r = pane(p);
            glm::dvec2 start = r.centre() + glm::dvec2(0.3 * r.w, 0.3 * r.h);
            const FocusOnScreen f = focusOnScreen(m_.scene(), p, r);
            if (m_.mode() == Mode::FocusMove) start = f.centre;  // drag the focus itself
            else if (f.contains(start)) start = r.centre() - glm::dvec2(0.4 * r.w, 0.4 * r.h);
            if (m_.mode() == Mode::Slice && p == Pane::Volume) {
                // Slices are paged by dragging in a slice pane (7.2.2).
                const Rect a = pane(Pane::Axial);
                start = a.centre() + glm::dvec2(0.4 * a.w, 0.4 * a.h);
                drag(start, glm::dvec2(0, -y) * (0.5 * a.h));
                break;
            }
            // Half a pane height is one second of full deflection.
            drag(start, glm::dvec2(x, -y) * (0.5 * r.h) * 0.5);
            drag(start + glm::dvec2(x, -y) * (0.5 * r.h) * 0.5, glm::dvec2(x, -y) * (0.5 * r.h) * 0.5);
            break;
        }
        case Device::Joystick:
            axes({x, -y, 0, 0, 0, 0});
            tick(1.0);
            axes({});
            break;
        case Device::Keyboard: {
            // The arrows are full deflections: held for the share of the
            // second that gives the same amount.
            const int horizontal = x > 0 ? kKeyRight : kKeyLeft, vertical = y > 0 ? kKeyUp : kKeyDown;
            if (x != 0) {
                key(horizontal, true);
                tick(std::abs(x));
                key(horizontal, false);
            }
            if (y != 0) {
                key(vertical, true);
                tick(std::abs(y));
                key(vertical, false);
            }
            break;
        }
        case Device::SpaceMouse:
            // Rotation turns the volume; translation moves the focus or drives the parameters.
            if (m_.mode() == Mode::Rotate) axes({0, 0, 0, -y, 0, -x});
            else axes({x, 0, -y, 0, 0, 0});
            tick(1.0);
            axes({});
            break;
        }
    }
    void selectPane(Pane target) {
        if (device_ == Device::Mouse) {
            click(pane(target).centre() + glm::dvec2(0.45 * pane(target).w, 0.45 * pane(target).h));
        } else if (device_ == Device::Joystick || device_ == Device::Keyboard) {
            for (int i = 0; i < kPaneCount && m_.scene().layout.active != target; ++i) tapButton(3);
        } else {
            const Mode before = m_.mode();
            selectMode(Mode::View);
            for (int i = 0; i < kPaneCount && m_.scene().layout.active != target; ++i) {
                axes({1, 0, 0, 0, 0, 0});
                tick(0.1);
                axes({});
                tick(0.1);
            }
            selectMode(before);
        }
    }
    void holdReset(double seconds) {
        if (device_ == Device::Mouse) {
            const auto c = toolbarButton(ButtonKind::Reset).rect.centre();
            pointer(c, 0, true);
            tick(seconds);
            pointer(c, 0, false);
        } else {
            holdButton(0, seconds);
        }
    }
    void holdClose(double seconds) {
        if (device_ == Device::Mouse) {
            const auto c = toolbarButton(ButtonKind::Close).rect.centre();
            pointer(c, 0, true);
            tick(seconds);
            pointer(c, 0, false);
        } else {
            holdButton(1, seconds);
        }
    }
    void openCase(int index) {
        if (device_ == Device::Mouse) {
            const TileGrid grid = m_.caseGrid();
            click(grid.tiles.at(static_cast<std::size_t>(index - grid.first)).centre());
        } else {
            while (m_.selectedCase() < index) push(Direction::Right);
            tapButton(0);
        }
    }

private:
    UiMachine& m_;
    Device device_;
    DeviceBinding binding_;
};

inline UiEvent loaded(const Scene& scene) {
    UiEvent e;
    e.kind = EventKind::CaseLoaded;
    e.scene = scene;
    return e;
}

inline UiEvent event(EventKind kind) {
    UiEvent e;
    e.kind = kind;
    e.dt = 0.1;
    return e;
}

}  // namespace volfocus::ui::test
