#pragma once
// The small phantom open in a UI machine with its own voxels picked
// (kiosk/ui/PaneScreen.h, volumePicker), as the app opens a case: for the
// tests of points on the 3D view and of what the devices reach.
#include "UiTestSupport.h"

#include "core/BodyMask.h"
#include "core/CtaPhantom.h"
#include "kiosk/ui/PaneScreen.h"

#include <gtest/gtest.h>

namespace volfocus::ui::test {

struct SmallPhantom {
    CtaPhantom phantom;
    BodyMask bodyMask;
};

inline const SmallPhantom& smallPhantom() {
    static const SmallPhantom p = [] {
        auto phantom = makeCtaPhantom(ctaPhantomParams(CtaPhantomSize::Small));
        EXPECT_TRUE(phantom.ok());
        auto mask = computeBodyMask(phantom->volume);
        EXPECT_TRUE(mask.ok());
        return SmallPhantom{std::move(*phantom), std::move(*mask)};
    }();
    return p;
}

// Opens the first test case through `d` and loads the small phantom into
// `m` at 1920 x 1080, framed on its body, with its picker.
inline void openSmallPhantom(UiMachine& m, Driver& d) {
    const SmallPhantom& s = smallPhantom();
    d.openCase(0);
    CaseLook look = testLook();
    look.bodyBox = bodyBox(std::optional<BodyMask>(s.bodyMask));
    Scene scene = makeScene("phantom", s.phantom.volume.geometry(), s.phantom.defaultFocus, look,
                            volumePaneAspect(m.layout().width, m.layout().height, Layout{}));
    m.handle(loaded(scene));
    m.setVolumePicker(volumePicker(s.phantom.volume, &s.bodyMask));
}

}  // namespace volfocus::ui::test
