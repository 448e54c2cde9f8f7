#include "render/RenderTarget.h"

#include "core/Format.h"

#include <algorithm>
#include <cmath>

namespace volfocus::render {

Result<RenderTarget> RenderTarget::create(int width, int height) {
    GLint maxSize = 0;
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &maxSize);
    if (width < 1 || height < 1 || width > maxSize || height > maxSize) {
        return Error{format("An image of {} x {} pixels was asked for; this GL renders 1 to {} per side.", width,
                            height, maxSize)};
    }
    RenderTarget t;
    t.width_ = width;
    t.height_ = height;
    t.colour_ = makeTexture();
    glBindTexture(GL_TEXTURE_2D, t.colour_.id());
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA8, width, height);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    t.framebuffer_ = makeFramebuffer();
    glBindFramebuffer(GL_FRAMEBUFFER, t.framebuffer_.id());
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, t.colour_.id(), 0);
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
        return Error{format("The {} x {} RGBA8 framebuffer is incomplete (status 0x{}).", width, height,
                            static_cast<unsigned>(status))};
    }
    if (const char* e = takeGlError()) {
        return Error{format("Creating a {} x {} framebuffer raised {}.", width, height, e)};
    }
    return t;
}

void RenderTarget::bind() const {
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_.id());
    glViewport(0, 0, width_, height_);
}

Result<void> RenderTarget::blitTo(const RenderTarget& to) const {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer_.id());
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, to.framebuffer_.id());
    glBlitFramebuffer(0, 0, width_, height_, 0, 0, to.width_, to.height_, GL_COLOR_BUFFER_BIT, GL_LINEAR);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    if (const char* e = takeGlError()) {
        return Error{
            format("Scaling a {} x {} picture to {} x {} raised {}.", width_, height_, to.width_, to.height_, e)};
    }
    return success();
}

Result<Image> RenderTarget::read() const {
    Image image = Image::blank(width_, height_, 4);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_.id());
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, image.pixels.data());
    if (const char* e = takeGlError()) {
        return Error{format("Reading back the {} x {} framebuffer raised {}.", width_, height_, e)};
    }
    // GL's first row is the bottom one.
    const std::size_t rowBytes = static_cast<std::size_t>(width_) * 4;
    for (int y = 0; y < height_ / 2; ++y) {
        auto top = image.pixels.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(y) * rowBytes);
        auto bottom =
            image.pixels.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(height_ - 1 - y) * rowBytes);
        std::swap_ranges(top, top + static_cast<std::ptrdiff_t>(rowBytes), bottom);
    }
    return image;
}

}  // namespace volfocus::render
