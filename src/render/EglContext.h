#pragma once
// A headless OpenGL ES 3 context through EGL without any window or pbuffer,
// rendering only into framebuffer objects (EGL_KHR_surfaceless_context).
// By default on EGL_PLATFORM_SURFACELESS_MESA (Mesa llvmpipe in CI); on
// request on one EGL device (EGL_EXT_device_enumeration and
// EGL_EXT_platform_device), which is how the NVIDIA driver renders without
// an X server. VOLFOCUS_EGL_DEVICE=N picks the device for the CLI and the
// benchmarks (createFromEnvironment).

#include "core/Result.h"

#include <EGL/egl.h>

#include <optional>
#include <string>
#include <vector>

namespace volfocus::render {

struct GlInfo {
    std::string vendor;
    std::string renderer;  // GL_RENDERER, named in every benchmark report
    std::string version;
    std::string extensions;  // space-separated GL_EXTENSIONS

    bool hasExtension(const std::string& name) const;
};

// One entry of eglQueryDevicesEXT, in the order EGL lists them. With libglvnd
// the list spans every vendor library (an NVIDIA machine with Mesa installed
// lists the GPUs and Mesa's software device), so the index alone does not say
// which is which: the name does.
struct EglDeviceInfo {
    int index = 0;
    std::string renderer;    // EGL_RENDERER_EXT (EGL_EXT_device_query_name), if offered
    std::string drmFile;     // EGL_DRM_DEVICE_FILE_EXT (EGL_EXT_device_drm), if offered
    std::string renderNode;  // EGL_DRM_RENDER_NODE_FILE_EXT, if offered and known
    std::string extensions;  // the device's EGL_EXTENSIONS
    bool software = false;   // EGL_MESA_device_software: llvmpipe, not a GPU

    // "1: NVIDIA H100 (/dev/dri/card1)", "0: software (EGL_MESA_device_software)".
    std::string describe() const;
};

// The devices this EGL lists; an error where it cannot enumerate them.
Result<std::vector<EglDeviceInfo>> listEglDevices();

struct EglContextOptions {
    // Absent: the surfaceless platform. Present: this index of listEglDevices().
    std::optional<int> device;
    // Create the context from an EGLConfig even where EGL_KHR_no_config_context
    // would allow none. Drivers without that extension (NVIDIA's 390 series)
    // always take this path; the option keeps it testable on Mesa.
    bool withConfig = false;
};

// VOLFOCUS_EGL_DEVICE's value: unset or empty gives the surfaceless platform,
// a whole decimal number from 0 the device of that index; anything else is
// refused with a sentence naming the value.
Result<EglContextOptions> parseEglDeviceSetting(const char* value);

// The one reader of VOLFOCUS_EGL_DEVICE, so that every program takes it alike.
Result<EglContextOptions> eglContextOptionsFromEnvironment();

class EglContext {
public:
    // Creates the display, an ES 3 context, and makes it current on the
    // calling thread.
    static Result<EglContext> create(const EglContextOptions& options = {});
    // create() with the device VOLFOCUS_EGL_DEVICE names, the surfaceless
    // platform when it is unset: what the CLI and the benchmarks call.
    static Result<EglContext> createFromEnvironment();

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

    Result<void> initialize(const EglContextOptions& options);

    EGLDisplay display_ = EGL_NO_DISPLAY;
    EGLContext context_ = EGL_NO_CONTEXT;
    GlInfo info_;
};

}  // namespace volfocus::render
