#include "kiosk/app/ShownCase.h"

#include "core/Format.h"

#include <GLES3/gl3.h>

#include <string>

namespace volfocus::kiosk {

Result<ShownCase> ShownCase::create() {
    auto str = [](GLenum e) {
        const auto* s = glGetString(e);
        return s ? std::string(reinterpret_cast<const char*>(s)) : std::string();  // GL returns GLubyte*
    };
    render::GlInfo gl;
    gl.vendor = str(GL_VENDOR);
    gl.renderer = str(GL_RENDERER);
    gl.version = str(GL_VERSION);
    gl.extensions = str(GL_EXTENSIONS);
    auto volumes = render::VolumeRenderer::create();
    if (!volumes) return volumes.error();
    auto slices = render::SliceRenderer::create();
    if (!slices) return slices.error();
    return ShownCase(std::move(gl), std::move(volumes.value()), std::move(slices.value()));
}

Result<void> ShownCase::upload(LoadedVolume volume) {
    loaded_.emplace(std::move(volume));
    gpu_.reset();
    auto gpu = render::GpuVolume::create(gl_, loaded_->volume, std::move(loaded_->emptySpace));
    if (!gpu) return Error{volfocus::format("Case {} cannot be shown: {}", loader_.caseId(), gpu.error().message)};
    if (loaded_->bodyMask) {
        if (auto r = gpu->prepareBodyMask(*loaded_->bodyMask, std::move(loaded_->maskedEmptySpace)); !r)
            return Error{volfocus::format("Case {} cannot be shown: {}", loader_.caseId(), r.error().message)};
    }
    if (!loaded_->gradients.empty()) {
        if (auto r = gpu->startGradients(std::move(loaded_->gradients)); !r)
            return Error{volfocus::format("Case {} cannot be shown: {}", loader_.caseId(), r.error().message)};
    }
    gpu_.emplace(std::move(gpu.value()));
    panes_.clear();
    return success();
}

void ShownCase::close() {
    gpu_.reset();
    loaded_.reset();
    loader_.cancel();
}

Result<void> ShownCase::uploadGradientSlab() {
    if (!gpu_ || !gpu_->gradientsPending()) return success();
    auto done = gpu_->continueGradients(kGradientSlabBytes);
    if (!done) {
        return Error{volfocus::format("Case {} is lit from the neighbours of each sample: {}", loader_.caseId(),
                                      done.error().message)};
    }
    // Lit from the texture from now on: the 3D view refines anew, so that
    // no part of the picture keeps the neighbours' lighting.
    if (*done) panes_.redrawVolume();
    return success();
}

Result<void> ShownCase::renderPanes(const ui::UiMachine& machine) {
    if (!gpu_) return success();
    return panes_.render(*gpu_, volumeRenderer_, sliceRenderer_, machine.scene(), machine.layout(), machine.moving(),
                         loaded_->bodyMask ? &*loaded_->bodyMask : nullptr);
}

}  // namespace volfocus::kiosk
