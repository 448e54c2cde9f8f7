#pragma once
// An offscreen RGBA8 framebuffer (there is no window surface in a
// surfaceless context) and its read-back, top row first.

#include "core/Image.h"
#include "core/Result.h"
#include "render/GlObjects.h"

namespace volfocus::render {

class RenderTarget {
public:
    static Result<RenderTarget> create(int width, int height);

    // Binds the framebuffer and sets the viewport to all of it.
    void bind() const;
    int width() const { return width_; }
    int height() const { return height_; }

    // Scales this target's picture onto all of `to` with linear filtering
    // (the interactive quality level renders small and is shown large).
    Result<void> blitTo(const RenderTarget& to) const;

    // RGBA, 4 channels, top row first.
    Result<Image> read() const;

private:
    RenderTarget() = default;
    Texture colour_;
    Framebuffer framebuffer_;
    int width_ = 0;
    int height_ = 0;
};

}  // namespace volfocus::render
