#include "render/EglContext.h"

#include "core/Format.h"
#include "core/ParseNumber.h"

#include <EGL/eglext.h>
#include <GLES3/gl3.h>

#include <algorithm>
#include <cstdlib>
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

}  // namespace

bool GlInfo::hasExtension(const std::string& name) const { return hasWord(extensions.c_str(), name.c_str()); }

namespace {

constexpr const char* kDeviceVariable = "VOLFOCUS_EGL_DEVICE";

struct DeviceFunctions {
    PFNEGLQUERYDEVICESEXTPROC queryDevices = nullptr;
    PFNEGLQUERYDEVICESTRINGEXTPROC queryString = nullptr;
};

Result<DeviceFunctions> deviceFunctions() {
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    // EGL_EXT_device_base is the older single name for enumeration and query.
    const bool base = hasWord(client, "EGL_EXT_device_base");
    if (!base && !hasWord(client, "EGL_EXT_device_enumeration")) {
        return Error{"This EGL lacks EGL_EXT_device_enumeration, so it cannot list its devices; "
                     "without a device the surfaceless platform still serves."};
    }
    if (!base && !hasWord(client, "EGL_EXT_device_query")) {
        return Error{"This EGL lacks EGL_EXT_device_query, so its devices cannot be told apart; "
                     "without a device the surfaceless platform still serves."};
    }
    DeviceFunctions f;
    f.queryDevices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    f.queryString = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(eglGetProcAddress("eglQueryDeviceStringEXT"));
    if (f.queryDevices == nullptr || f.queryString == nullptr) {
        return Error{"This EGL names EGL_EXT_device_enumeration and EGL_EXT_device_query, yet eglGetProcAddress "
                     "gives no eglQueryDevicesEXT or eglQueryDeviceStringEXT."};
    }
    return f;
}

struct Devices {
    std::vector<EGLDeviceEXT> handles;
    std::vector<EglDeviceInfo> infos;
};

Result<Devices> queryDevices() {
    VOLFOCUS_TRY(auto f, deviceFunctions());
    EGLint count = 0;
    if (f.queryDevices(0, nullptr, &count) != EGL_TRUE) {
        return Error{format("eglQueryDevicesEXT could not count the devices ({}).", eglErrorText())};
    }
    Devices d;
    d.handles.resize(static_cast<std::size_t>(std::max(count, 0)));
    if (count > 0 && f.queryDevices(count, d.handles.data(), &count) != EGL_TRUE) {
        return Error{
            format("eglQueryDevicesEXT could not list its {} devices ({}).", d.handles.size(), eglErrorText())};
    }
    d.handles.resize(static_cast<std::size_t>(std::max(count, 0)));
    for (std::size_t i = 0; i < d.handles.size(); ++i) {
        auto text = [&](EGLint name) {
            const char* s = f.queryString(d.handles[i], name);
            return std::string(s != nullptr ? s : "");
        };
        EglDeviceInfo info;
        info.index = static_cast<int>(i);
        info.extensions = text(EGL_EXTENSIONS);
        const char* ext = info.extensions.c_str();
        // Each string is asked for only where the device names its extension:
        // the query of an unoffered name is an EGL_BAD_ATTRIBUTE. Mesa's software
        // device names EGL_EXT_device_drm_render_node yet has no node (null).
        if (hasWord(ext, "EGL_EXT_device_query_name")) info.renderer = text(EGL_RENDERER_EXT);
        if (hasWord(ext, "EGL_EXT_device_drm")) info.drmFile = text(EGL_DRM_DEVICE_FILE_EXT);
        if (hasWord(ext, "EGL_EXT_device_drm_render_node")) info.renderNode = text(EGL_DRM_RENDER_NODE_FILE_EXT);
        info.software = hasWord(ext, "EGL_MESA_device_software");
        d.infos.push_back(std::move(info));
    }
    return d;
}

std::string listing(const std::vector<EglDeviceInfo>& devices) {
    std::string s;
    for (const EglDeviceInfo& d : devices) s += (s.empty() ? "" : ", ") + d.describe();
    return s;
}

Result<EGLDisplay> deviceDisplay(int index, std::string& where) {
    if (index < 0) return Error{format("EGL device {} was asked for; device indices start at 0.", index)};
    auto devices = queryDevices();
    if (!devices) return Error{format("EGL device {} was asked for. {}", index, devices.error().message)};
    const std::size_t count = devices->infos.size();
    if (static_cast<std::size_t>(index) >= count) {
        if (count == 0) return Error{format("EGL device {} was asked for; this EGL lists no devices.", index)};
        return Error{format("EGL device {} was asked for; this EGL lists {} device{} ({}).", index, count,
                            count == 1 ? "" : "s", listing(devices->infos))};
    }
    const EglDeviceInfo& info = devices->infos[static_cast<std::size_t>(index)];
    where = "EGL device " + info.describe();
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!hasWord(client, "EGL_EXT_platform_device")) {
        return Error{format("This EGL lacks EGL_EXT_platform_device, so no display can be opened on {}.", where)};
    }
    // EGL_EXT_platform_device: the native display is the EGLDeviceEXT itself,
    // no X server or DRM master needed (how NVIDIA's driver renders headless).
    EGLDisplay display = EGL_NO_DISPLAY;
    auto getPlatformDisplay =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    EGLDeviceEXT handle = devices->handles[static_cast<std::size_t>(index)];
    if (getPlatformDisplay != nullptr) {
        display = getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, handle, nullptr);
    } else {
        display = eglGetPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, handle, nullptr);
    }
    if (display == EGL_NO_DISPLAY) {
        return Error{format("eglGetPlatformDisplay(EGL_PLATFORM_DEVICE_EXT) gave no display on {} ({}).", where,
                            eglErrorText())};
    }
    return display;
}

EGLDisplay surfacelessDisplay() {
    // eglGetPlatformDisplay is core in EGL 1.5; the EXT entry point serves 1.4.
    auto getPlatformDisplay =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (getPlatformDisplay != nullptr) {
        return getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    }
    return eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
}

}  // namespace

std::string EglDeviceInfo::describe() const {
    std::string details;
    auto add = [&](const std::string& part) {
        if (!part.empty()) details += (details.empty() ? "" : ", ") + part;
    };
    add(drmFile);
    if (renderNode != drmFile) add(renderNode);
    if (software) add("EGL_MESA_device_software");
    const std::string name = !renderer.empty() ? renderer : software ? "software" : "device";
    return format("{}: {}", index, name) + (details.empty() ? "" : " (" + details + ")");
}

Result<std::vector<EglDeviceInfo>> listEglDevices() {
    VOLFOCUS_TRY(auto devices, queryDevices());
    return std::move(devices.infos);
}

Result<EglContextOptions> parseEglDeviceSetting(const char* value) {
    EglContextOptions options;
    if (value == nullptr || *value == '\0') return options;
    const std::string text = value;
    // Nine digits at most are always an int; no device list is that long.
    const bool index =
        text.size() <= 9 && std::all_of(text.begin(), text.end(), [](char ch) { return ch >= '0' && ch <= '9'; });
    if (!index) {
        return Error{format("{} is \"{}\"; it takes an EGL device index from 0 (volfocus-render "
                            "--list-gl-devices lists them), or stays unset for the surfaceless platform.",
                            kDeviceVariable, text)};
    }
    options.device = *parseWholeNumber<int>(text);
    return options;
}

Result<EglContextOptions> eglContextOptionsFromEnvironment() {
    return parseEglDeviceSetting(std::getenv(kDeviceVariable));
}

Result<EglContext> EglContext::create(const EglContextOptions& options) {
    EglContext c;
    VOLFOCUS_TRY(c.initialize(options));
    return c;
}

Result<EglContext> EglContext::createFromEnvironment() {
    VOLFOCUS_TRY(auto options, eglContextOptionsFromEnvironment());
    auto created = create(options);
    if (!created && options.device) {
        return Error{format("{} {}={} chose that device; unset, the surfaceless platform renders.",
                            created.error().message, kDeviceVariable, *options.device)};
    }
    return created;
}

Result<void> EglContext::initialize(const EglContextOptions& options) {
    std::string where = "the surfaceless platform";
    if (options.device) {
        VOLFOCUS_TRY(auto display, deviceDisplay(*options.device, where));
        display_ = display;
    } else {
        const char* clientExtensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
        if (!hasWord(clientExtensions, "EGL_MESA_platform_surfaceless")) {
            return Error{"This EGL has no surfaceless platform (EGL_MESA_platform_surfaceless is missing); "
                         "a headless OpenGL ES context cannot be created."};
        }
        display_ = surfacelessDisplay();
        if (display_ == EGL_NO_DISPLAY) {
            return Error{"eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA) gave no display."};
        }
    }
    EGLint major = 0, minor = 0;
    if (eglInitialize(display_, &major, &minor) != EGL_TRUE) {
        display_ = EGL_NO_DISPLAY;
        return Error{format("eglInitialize failed on {} ({}).", where, eglErrorText())};
    }
    const char* displayExtensions = eglQueryString(display_, EGL_EXTENSIONS);
    if (!hasWord(displayExtensions, "EGL_KHR_surfaceless_context")) {
        return Error{format("The EGL display on {} lacks EGL_KHR_surfaceless_context, so a context cannot be "
                            "made current without a surface.",
                            where)};
    }
    // The bound API is per thread; ES is its default, bound anyway so that a
    // thread that bound desktop GL elsewhere still gets an ES context.
    if (eglBindAPI(EGL_OPENGL_ES_API) != EGL_TRUE) {
        return Error{format("eglBindAPI(EGL_OPENGL_ES_API) failed ({}).", eglErrorText())};
    }
    EGLConfig config = EGL_NO_CONFIG_KHR;
    if (options.withConfig || !hasWord(displayExtensions, "EGL_KHR_no_config_context")) {
        // Any ES 3 capable config will do: no surface is ever made from it.
        // EGL_SURFACE_TYPE defaults to EGL_WINDOW_BIT, which no config of a
        // device display has (NVIDIA's are pbuffer and stream ones), so it is
        // left out of the match with EGL_DONT_CARE.
        const EGLint attributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_ES3_BIT, EGL_SURFACE_TYPE, EGL_DONT_CARE,
                                     EGL_NONE};
        EGLint count = 0;
        if (eglChooseConfig(display_, attributes, &config, 1, &count) != EGL_TRUE || count < 1) {
            return Error{format("The EGL display on {} offers no OpenGL ES 3 config.", where)};
        }
    }
    const EGLint contextAttributes[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 0, EGL_NONE};
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, contextAttributes);
    if (context_ == EGL_NO_CONTEXT) {
        return Error{format("eglCreateContext for OpenGL ES 3.0 on {} failed ({}).", where, eglErrorText())};
    }
    VOLFOCUS_TRY(makeCurrent());
    info_.vendor = glString(GL_VENDOR);
    info_.renderer = glString(GL_RENDERER);
    info_.version = glString(GL_VERSION);
    GLint count = 0;
    glGetIntegerv(GL_NUM_EXTENSIONS, &count);
    for (GLint i = 0; i < count; ++i) {
        const auto* e = reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, static_cast<GLuint>(i)));
        if (e == nullptr) continue;
        if (!info_.extensions.empty()) info_.extensions += ' ';
        info_.extensions += e;
    }
    return success();
}

Result<void> EglContext::makeCurrent() const {
    if (eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_) != EGL_TRUE) {
        return Error{format("eglMakeCurrent without a surface failed ({}).", eglErrorText())};
    }
    return success();
}

EglContext::EglContext(EglContext&& other) noexcept
    : display_(std::exchange(other.display_, EGL_NO_DISPLAY)), context_(std::exchange(other.context_, EGL_NO_CONTEXT)),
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

}  // namespace volfocus::render
