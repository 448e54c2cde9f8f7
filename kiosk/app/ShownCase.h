#pragma once
// The case the kiosk opens and shows: read on a worker thread (CaseLoader),
// its voxels uploaded to the GPU on this one, and the Explore panes
// rendered from them (PaneRenderer) by renderers made once for the window's
// GL context.

#include "core/Result.h"
#include "kiosk/CaseLoader.h"
#include "kiosk/app/PaneRenderer.h"
#include "kiosk/ui/UiMachine.h"
#include "render/EglContext.h"
#include "render/GpuVolume.h"
#include "render/SliceRenderer.h"
#include "render/VolumeRenderer.h"

#include <cstddef>
#include <optional>

namespace volfocus::kiosk {

// The gradient texture's share of one frame: 4 MiB of slices, about 15 ms
// of llvmpipe's upload (the full phantom's 288 MB in 72 frames) and well
// under a millisecond of a GPU's.
inline constexpr std::size_t kGradientSlabBytes = std::size_t{4} << 20;

class ShownCase {
public:
    // On the GL context that is current: what it is, and the renderers.
    static Result<ShownCase> create();
    const render::GlInfo& gl() const { return gl_; }

    CaseLoader& loader() { return loader_; }
    const CaseLoader& loader() const { return loader_; }
    // The loader's case, loaded, to the GPU; an Error names the case.
    Result<void> upload(LoadedVolume volume);
    // The case shown, as read with its voxels; null before one is.
    const LoadedVolume* loaded() const { return loaded_ ? &*loaded_ : nullptr; }
    // The load dropped, the case's textures freed.
    void close();

    // The next slab of the gradient texture (kGradientSlabBytes), once a
    // frame until it is in; an Error leaves the case lit from the neighbours.
    Result<void> uploadGradientSlab();
    // The machine's scene into the panes; nothing until a case is uploaded.
    Result<void> renderPanes(const ui::UiMachine& machine);
    PaneRenderer& panes() { return panes_; }

private:
    ShownCase(render::GlInfo gl, render::VolumeRenderer volumes, render::SliceRenderer slices)
        : gl_(std::move(gl)), volumeRenderer_(std::move(volumes)), sliceRenderer_(std::move(slices)) {}

    render::GlInfo gl_;
    render::VolumeRenderer volumeRenderer_;
    render::SliceRenderer sliceRenderer_;
    CaseLoader loader_;
    // Kept in place while shown: the 3D view's renderer keeps the body
    // mask's texture by its address (kiosk/CaseLoader.h).
    std::optional<LoadedVolume> loaded_;
    std::optional<render::GpuVolume> gpu_;
    PaneRenderer panes_;
};

}  // namespace volfocus::kiosk
