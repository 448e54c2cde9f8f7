#include "kiosk/app/PaneRenderer.h"

#include "core/Format.h"
#include "core/SceneSetup.h"
#include "kiosk/app/FrameClock.h"
#include "kiosk/ui/PaneScreen.h"
#include "kiosk/ui/SceneText.h"

#include <algorithm>
#include <optional>
#include <sstream>
#include <utility>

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
    volume_.clear();
    volumeKey_.clear();
    restSinceUs_.reset();
    slices_.clear();
    sliceKey_.clear();
}

const render::RenderTarget* PaneRenderer::target(int pane) const {
    if (static_cast<Pane>(pane) == Pane::Volume) return volume_.shown();
    auto it = slices_.find(pane);
    return it == slices_.end() ? nullptr : &it->second;
}

std::optional<double> PaneRenderer::takeRefinedMs() { return std::exchange(refinedMs_, std::nullopt); }

Result<void> PaneRenderer::render(render::GpuVolume& gpu, render::VolumeRenderer& volumes,
                                  render::SliceRenderer& slices, const Scene& scene, const ScreenLayout& l, bool moving,
                                  const BodyMask* bodyMask) {
    const std::string sceneKey = volumeKeyOf(viewStateText(scene));
    const std::string sliceKey = sliceKeyOf(sceneKey, scene);
    // The same effects a picked point goes back through (kiosk/ui/PaneScreen.h).
    VOLFOCUS_TRY(const std::optional<FocusContext> effects, sceneEffects(scene));
    for (int p = 0; p < kPaneCount; ++p) {
        const auto& rect = l.panes[static_cast<std::size_t>(p)];
        if (!rect) continue;
        const int w = std::max(1, static_cast<int>(rect->w));
        const int h = std::max(1, static_cast<int>(rect->h));
        if (static_cast<Pane>(p) == Pane::Volume) {
            const std::string key = volfocus::format("{}x{}\n", w, h) + sceneKey;
            const render::ViewFrame frame{.width = w,
                                          .height = h,
                                          .changed = key != volumeKey_,
                                          .moving = moving,
                                          .interaction =
                                              pacing_.adaptive ? level_.level() : qualityLevel(Quality::Interactive),
                                          .budget = pacing_.budget,
                                          .inputWaiting = pacing_.inputWaiting};
            if (!volume_.needsDraw(frame)) continue;
            VOLFOCUS_TRY(gpu.setTransferFunction(scene.transfer));
            VOLFOCUS_TRY(gpu.setEffects(effects));
            // The scene a pick walks too (kiosk/ui/PaneScreen.h).
            const VolumeRenderParams params = volumeRenderParams(scene, effects, bodyMask);
            const std::int64_t startUs = steadyUs();
            VOLFOCUS_TRY(const render::ViewFrameWork work, volume_.draw(gpu, volumes, params, frame));
            volumeKey_ = key;
            // Every interaction-level picture, moving or the first at rest (a
            // case opened, a toggle), tells the level what it costs.
            if (pacing_.adaptive && work.interactionMs) level_.rendered(*work.interactionMs);
            if (moving || frame.changed) restSinceUs_.reset();
            if (!moving && !restSinceUs_) restSinceUs_ = startUs;
            if (work.finished && restSinceUs_) refinedMs_ = static_cast<double>(steadyUs() - *restSinceUs_) * 1e-3;
            continue;
        }
        auto it = slices_.find(p);
        if (it == slices_.end() || it->second.width() != w || it->second.height() != h) {
            slices_.erase(p);
            VOLFOCUS_TRY(auto t, render::RenderTarget::create(w, h));
            it = slices_.emplace(p, std::move(t)).first;
            sliceKey_.erase(p);
        }
        // Slices are re-rendered only when what they show changed.
        const std::string key = volfocus::format("{}x{}\n", w, h) + sliceKey;
        if (sliceKey_[p] == key) continue;
        VOLFOCUS_TRY(gpu.setTransferFunction(scene.transfer));
        VOLFOCUS_TRY(gpu.setEffects(effects));
        SliceRenderParams params;
        params.view = sliceView(scene, static_cast<Pane>(p));
        params.transfer = scene.transfer;
        params.effects = effects;
        VOLFOCUS_TRY(slices.render(gpu, params, it->second));
        sliceKey_[p] = key;
    }
    return success();
}

}  // namespace volfocus::kiosk
