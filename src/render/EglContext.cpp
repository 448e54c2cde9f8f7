#include "render/EglContext.h"

#include "core/Format.h"

#include <EGL/eglext.h>
#include <GLES3/gl3.h>

#include <cstring>
#include <sstream>
#include <utility>

namespace volfocus::render {

namespace {

bool hasWord(const char* list, const char* word) {
    if (list == nullptr) return false;
    std::istringstream in(list);
    std::string w;
    while (in >> w) {
        if (w == word) return true;
    }
    return false;
}

std::string glString(GLenum name) {
    const auto* s = reinterpret_cast<const char*>(glGetString(name));
    return s != nullptr ? s : "";
}

std::string eglErrorText() {
    std::ostringstream out;
    out << "EGL error 0x" << std::hex << eglGetError();
    return out.str();
}

} // namespace

bool GlInfo::hasExtension(const std::string& name) const { return hasWord(extensions.c_str(), name.c_str()); }

Result<EglContext> EglContext::create() {
    const char* clientExtensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!hasWord(clientExtensions, "EGL_MESA_platform_surfaceless")) {
        return Error{"This EGL has no surfaceless platform (EGL_MESA_platform_surfaceless is missing); "
                     "a headless OpenGL ES context cannot be created."};
    }
    EglContext c;
    // eglGetPlatformDisplay is core in EGL 1.5; the EXT entry point serves 1.4.
    auto getPlatformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (getPlatformDisplay != nullptr) {
        c.display_ = getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    } else {
        c.display_ = eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    }
    if (c.display_ == EGL_NO_DISPLAY) {
        return Error{"eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA) gave no display."};
    }
    EGLint major = 0, minor = 0;
    if (eglInitialize(c.display_, &major, &minor) != EGL_TRUE) {
        c.display_ = EGL_NO_DISPLAY;
        return Error{format("eglInitialize failed on the surfaceless display ({}).", eglErrorText())};
    }
    const char* displayExtensions = eglQueryString(c.display_, EGL_EXTENSIONS);
    if (!hasWord(displayExtensions, "EGL_KHR_surfaceless_context")) {
        return Error{"The EGL display lacks EGL_KHR_surfaceless_context, so a context cannot be made "
                     "current without a surface."};
    }
    if (eglBindAPI(EGL_OPENGL_ES_API) != EGL_TRUE) {
        return Error{format("eglBindAPI(EGL_OPENGL_ES_API) failed ({}).", eglErrorText())};
    }
    EGLConfig config = EGL_NO_CONFIG_KHR;
    if (!hasWord(displayExtensions, "EGL_KHR_no_config_context")) {
        // Without no_config contexts any ES 3 capable config will do: we
        // never create a surface from it.
        const EGLint attributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_ES3_BIT, EGL_NONE};
        EGLint count = 0;
        if (eglChooseConfig(c.display_, attributes, &config, 1, &count) != EGL_TRUE || count < 1) {
            return Error{"The EGL display offers no OpenGL ES 3 config."};
        }
    }
    const EGLint contextAttributes[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 0,
                                        EGL_NONE};
    c.context_ = eglCreateContext(c.display_, config, EGL_NO_CONTEXT, contextAttributes);
    if (c.context_ == EGL_NO_CONTEXT) {
        return Error{format("eglCreateContext for OpenGL ES 3.0 failed ({}).", eglErrorText())};
    }
    if (auto current = c.makeCurrent(); !current) return current.error();
    c.info_.vendor = glString(GL_VENDOR);
    c.info_.renderer = glString(GL_RENDERER);
    c.info_.version = glString(GL_VERSION);
    GLint count = 0;
    glGetIntegerv(GL_NUM_EXTENSIONS, &count);
    for (GLint i = 0; i < count; ++i) {
        const auto* e = reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, static_cast<GLuint>(i)));
        if (e == nullptr) continue;
        if (!c.info_.extensions.empty()) c.info_.extensions += ' ';
        c.info_.extensions += e;
    }
    return c;
}

Result<void> EglContext::makeCurrent() const {
    if (eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_) != EGL_TRUE) {
        return Error{format("eglMakeCurrent without a surface failed ({}).", eglErrorText())};
    }
    return success();
}

EglContext::EglContext(EglContext&& other) noexcept
    : display_(std::exchange(other.display_, EGL_NO_DISPLAY)),
      context_(std::exchange(other.context_, EGL_NO_CONTEXT)),
      info_(std::move(other.info_)) {}

EglContext& EglContext::operator=(EglContext&& other) noexcept {
    if (this != &other) {
        release();
        display_ = std::exchange(other.display_, EGL_NO_DISPLAY);
        context_ = std::exchange(other.context_, EGL_NO_CONTEXT);
        info_ = std::move(other.info_);
    }
    return *this;
}

EglContext::~EglContext() { release(); }

void EglContext::release() {
    if (display_ == EGL_NO_DISPLAY) return;
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
    // eglTerminate is left out on purpose: the display is shared per process
    // and terminating it would invalidate any other EglContext still alive.
    context_ = EGL_NO_CONTEXT;
    display_ = EGL_NO_DISPLAY;
}

} // namespace volfocus::render
