#include "kiosk/app/PaneRenderer.h"

#include "core/Format.h"
#include "core/SceneSetup.h"
#include "kiosk/ui/PaneScreen.h"
#include "kiosk/ui/SceneText.h"

#include <algorithm>
#include <optional>
#include <sstream>

namespace volfocus::kiosk {

using namespace volfocus::ui;

namespace {
bool anyEffect(const Scene& s) {
    return s.effects.mapping.kind != MappingKind::None || s.effects.attenuation.mode != AttenuationMode::Off ||
           s.effects.highlight.enabled;
}

// The lines of the view state the 3D view depends on: all but the
// measurements, which are drawn over the panes.
std::string volumeKeyOf(const std::string& viewState) {
    std::string key;
    std::istringstream lines(viewState);
    for (std::string line; std::getline(lines, line);)
        if (line.rfind("measurements ", 0) != 0) key += line + "\n";
    return key;
}

// The lines of the view state the slices depend on: not the camera (nor
// attenuation, which follows it).
std::string sliceKeyOf(const std::string& sceneKey, const Scene& scene) {
    std::string sliceKey;
    std::istringstream lines(sceneKey);
    for (std::string line; std::getline(lines, line);)
        // The crop box is the effects' domain, so it moves the slices' mapping.
        // Nor on the preset and the body mask, which are the 3D view's.
        if (line.rfind("camera ", 0) != 0 && line.rfind("attenuation ", 0) != 0 && line.rfind("render ", 0) != 0 &&
            line.rfind("preset ", 0) != 0 && line.rfind("outside-body ", 0) != 0 &&
            (line.rfind("crop ", 0) != 0 || anyEffect(scene)))
            sliceKey += line + "\n";
    return sliceKey;
}
}  // namespace

void PaneRenderer::clear() {
    targets_.clear();
    renderedKey_.clear();
}

render::RenderTarget* PaneRenderer::target(int pane) {
    auto it = targets_.find(pane);
    return it == targets_.end() ? nullptr : &it->second;
}

Result<void> PaneRenderer::render(render::GpuVolume& gpu, render::VolumeRenderer& volumes,
                                  render::SliceRenderer& slices, const Scene& scene, const ScreenLayout& l, bool moving,
                                  const BodyMask* bodyMask) {
    const std::string sceneKey = volumeKeyOf(viewStateText(scene));
    const std::string sliceKey = sliceKeyOf(sceneKey, scene);
    // The same effects a picked point goes back through (kiosk/ui/PaneScreen.h).
    auto sceneFx = sceneEffects(scene);
    if (!sceneFx) return sceneFx.error();
    const std::optional<FocusContext> effects = *sceneFx;
    for (int p = 0; p < kPaneCount; ++p) {
        const auto& rect = l.panes[static_cast<std::size_t>(p)];
        if (!rect) continue;
        // While the user moves, the 3D view drops to the interactive level
        // (fewer pixels, larger step) and refines when input stops.
        const bool coarse = static_cast<Pane>(p) == Pane::Volume && moving;
        const QualityLevel quality = qualityLevel(coarse ? Quality::Interactive : Quality::Full);
        const int w = std::max(1, static_cast<int>(rect->w) / quality.pixelDivisor);
        const int h = std::max(1, static_cast<int>(rect->h) / quality.pixelDivisor);
        auto it = targets_.find(p);
        if (it == targets_.end() || it->second.width() != w || it->second.height() != h) {
            auto t = render::RenderTarget::create(w, h);
            if (!t) return t.error();
            targets_.erase(p);
            it = targets_.emplace(p, std::move(t.value())).first;
            renderedKey_.erase(p);
        }
        // Panes are re-rendered only when what they show changed.
        const std::string key =
            volfocus::format("{}x{}\n", w, h) + (static_cast<Pane>(p) == Pane::Volume ? sceneKey : sliceKey);
        if (renderedKey_[p] == key) continue;
        if (auto r = gpu.setTransferFunction(scene.transfer); !r) return r;
        if (auto r = gpu.setEffects(effects); !r) return r;
        if (static_cast<Pane>(p) == Pane::Volume) {
            VolumeRenderParams params;
            params.camera = scene.camera;
            params.transfer = scene.transfer;
            params.effects = effects;
            params.raycast.mode = scene.compositeMode;
            params.preset = currentPreset(scene);
            // The preset's lighting; "shaded" asked for on a preset without
            // any (the user's choice in Rotate mode) gets the default one.
            if (scene.shaded)
                params.lighting = params.preset && params.preset->lighting ? *params.preset->lighting : Lighting{};
            // The 3D view only: the slices always show everything.
            params.bodyMask = scene.hideOutsideBody ? bodyMask : nullptr;
            params.raycast.crop = scene.crop;
            params.raycast.stepVoxels = quality.stepVoxels;
            if (auto r = volumes.render(gpu, params, it->second); !r) return r;
        } else {
            SliceRenderParams params;
            params.view = sliceView(scene, static_cast<Pane>(p));
            params.transfer = scene.transfer;
            params.effects = effects;
            if (auto r = slices.render(gpu, params, it->second); !r) return r;
        }
        renderedKey_[p] = key;
    }
    return success();
}

}  // namespace volfocus::kiosk
