#pragma once
// A headless OpenGL ES 3 context through EGL without any window or pbuffer:
// EGL_PLATFORM_SURFACELESS_MESA with EGL_KHR_no_config_context and
// EGL_KHR_surfaceless_context, rendering only into framebuffer objects.
// Used by tests, the CLI and the benchmarks (Mesa llvmpipe here, any GPU
// driver that offers the surfaceless platform elsewhere).

#include "core/Result.h"

#include <EGL/egl.h>

#include <string>

namespace volfocus::render {

struct GlInfo {
    std::string vendor;
    std::string renderer;  // GL_RENDERER, named in every benchmark report
    std::string version;
    std::string extensions;  // space-separated GL_EXTENSIONS

    bool hasExtension(const std::string& name) const;
};

class EglContext {
public:
    // Creates the display, an ES 3 context, and makes it current on the
    // calling thread.
    static Result<EglContext> create();

    EglContext(EglContext&& other) noexcept;
    EglContext& operator=(EglContext&& other) noexcept;
    EglContext(const EglContext&) = delete;
    EglContext& operator=(const EglContext&) = delete;
    ~EglContext();

    const GlInfo& info() const { return info_; }
    Result<void> makeCurrent() const;

private:
    EglContext() = default;
    void release();

    EGLDisplay display_ = EGL_NO_DISPLAY;
    EGLContext context_ = EGL_NO_CONTEXT;
    GlInfo info_;
};

} // namespace volfocus::render
