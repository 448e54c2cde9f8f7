// The kiosk's view state (kiosk/ui/SceneText.h): what it resumes from after
// a crash or a power cut and keeps in its snapshots, read back from disk.
// Any bytes give a view or an error that leaves the scene as it was, and
// what is written reads back unchanged.

#include "FuzzSupport.h"
#include "kiosk/ui/SceneText.h"

#include <cstdlib>

namespace {

using namespace volfocus;

// The case the state is applied to, as the kiosk loads it: a CT with its
// preset and a body mask, 0.45 x 0.45 x 0.8 mm voxels.
const ui::Scene& loadedCase() {
    static const ui::Scene scene = [] {
        const VolumeGeometry g = makeAxisAlignedGeometry({96, 96, 64}, {0.45, 0.45, 0.8}, glm::dvec3(-20, -20, -25));
        FocusRegion focus;
        focus.centreMm = {21.6, 21.6, 25.6};
        focus.halfSizeMm = glm::dvec3(6.0);
        ui::CaseLook look;
        look.preset = "ct-angio";
        look.bodyMask = true;
        return ui::makeScene("phantom-small", g, focus, look, 1.6);
    }();
    return scene;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string_view text = fuzz::asText(data, size);
    ui::Scene scene = loadedCase();
    const std::string before = ui::viewStateText(scene);
    if (auto r = ui::applyViewState(scene, text, "fuzz/view-state.txt"); !r) {
        fuzz::requireMessage(r.error());
        if (ui::viewStateText(scene) != before) std::abort();  // "on error `scene` is unchanged"
        return 0;
    }
    const std::string written = ui::viewStateText(scene);
    ui::Scene again = loadedCase();
    if (!ui::applyViewState(again, written, "fuzz/written.txt") || ui::viewStateText(again) != written) std::abort();
    return 0;
}
