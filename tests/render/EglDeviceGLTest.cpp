// Choosing the EGL device (EGL_EXT_device_enumeration, EGL_EXT_platform_device)
// on this machine's real EGL. Mesa lists its software device
// (EGL_MESA_device_software), so every path but the NVIDIA driver's own runs
// here; on a GPU machine the same tests cover the GPU's devices too.
#include "RenderTestSupport.h"

#include "core/Format.h"
#include "render/RenderTarget.h"

#include <EGL/eglext.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>

namespace volfocus::test {
namespace {

using namespace volfocus::render;

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

bool hasWord(const char* list, const std::string& word) {
    return list != nullptr && contains(" " + std::string(list) + " ", " " + word + " ");
}

std::vector<EglDeviceInfo> devices() {
    auto listed = listEglDevices();
    if (!listed) {
        ADD_FAILURE() << listed.error().message;
        return {};
    }
    return *listed;
}

EglContextOptions onDevice(int index, bool withConfig = false) {
    EglContextOptions options;
    options.device = index;
    options.withConfig = withConfig;
    return options;
}

// The device under the current display (EGL_EXT_device_query), EGL_NO_DEVICE_EXT
// where the display has none to name.
EGLDeviceEXT currentDevice() {
    auto queryDisplay =
        reinterpret_cast<PFNEGLQUERYDISPLAYATTRIBEXTPROC>(eglGetProcAddress("eglQueryDisplayAttribEXT"));
    EGLAttrib device = 0;
    if (queryDisplay == nullptr || queryDisplay(eglGetCurrentDisplay(), EGL_DEVICE_EXT, &device) != EGL_TRUE) {
        return EGL_NO_DEVICE_EXT;
    }
    return reinterpret_cast<EGLDeviceEXT>(device);
}

// What eglQueryDevicesEXT lists, asked directly rather than through the code
// under test.
std::vector<EGLDeviceEXT> deviceHandles() {
    auto query = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    EGLint count = 0;
    if (query == nullptr || query(0, nullptr, &count) != EGL_TRUE) return {};
    std::vector<EGLDeviceEXT> handles(static_cast<std::size_t>(count));
    if (count > 0 && query(count, handles.data(), &count) != EGL_TRUE) return {};
    return handles;
}

// A context that names a renderer could still be one that draws nothing:
// clear a framebuffer object and read the colour back. It must also be on the
// display asked for: a device's own, or the surfaceless one, and made from a
// config exactly when one was asked for (EGL_CONFIG_ID is 0 for a context made
// without one, EGL_KHR_no_config_context).
void expectRenders(const EglContextOptions& options, const std::string& what) {
    auto surfaceless = EglContext::create();
    ASSERT_TRUE(surfaceless.ok()) << surfaceless.error().message;
    const EGLDisplay surfacelessDisplay = eglGetCurrentDisplay();
    auto context = EglContext::create(options);
    ASSERT_TRUE(context.ok()) << what << ": " << context.error().message;
    if (options.device) {
        EXPECT_NE(eglGetCurrentDisplay(), surfacelessDisplay) << what;
        const auto handles = deviceHandles();
        ASSERT_LT(static_cast<std::size_t>(*options.device), handles.size()) << what;
        EXPECT_EQ(currentDevice(), handles[static_cast<std::size_t>(*options.device)]) << what;
    } else {
        EXPECT_EQ(eglGetCurrentDisplay(), surfacelessDisplay) << what;
    }
    EGLint configId = -1;
    ASSERT_EQ(eglQueryContext(eglGetCurrentDisplay(), eglGetCurrentContext(), EGL_CONFIG_ID, &configId), EGL_TRUE);
    const bool noConfig = hasWord(eglQueryString(eglGetCurrentDisplay(), EGL_EXTENSIONS), "EGL_KHR_no_config_context");
    EXPECT_EQ(configId != 0, options.withConfig || !noConfig) << what << ": EGL_CONFIG_ID " << configId;
    const GlInfo& info = context->info();
    std::cout << what << ": " << info.renderer << " (" << info.version << ")\n";
    EXPECT_FALSE(info.renderer.empty()) << what;
    EXPECT_EQ(info.version.rfind("OpenGL ES 3.", 0), 0u) << what << ": " << info.version;
    auto target = RenderTarget::create(4, 2);
    ASSERT_TRUE(target.ok()) << what << ": " << target.error().message;
    target->bind();
    glClearColor(1.0f, 0.0f, 1.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    auto image = target->read();
    ASSERT_TRUE(image.ok()) << what << ": " << image.error().message;
    const std::uint8_t* p = image->row(1) + 3 * image->channels;
    EXPECT_EQ(p[0], 255) << what;
    EXPECT_EQ(p[1], 0) << what;
    EXPECT_EQ(p[2], 255) << what;
}

// Sets an environment variable for one scope and puts the old value back.
class ScopedVariable {
public:
    ScopedVariable(const char* name, const char* value) : name_(name) {
        if (const char* old = std::getenv(name)) old_ = old;
        if (value != nullptr) setenv(name, value, 1);
        else unsetenv(name);
    }
    ~ScopedVariable() {
        if (old_) setenv(name_, old_->c_str(), 1);
        else unsetenv(name_);
    }
    ScopedVariable(const ScopedVariable&) = delete;
    ScopedVariable& operator=(const ScopedVariable&) = delete;

private:
    const char* name_;
    std::optional<std::string> old_;
};

CommandRun runCli(const std::string& environment, const std::string& arguments) {
    return runCommand(environment + " " + VOLFOCUS_RENDER_CLI + " " + arguments);
}

TEST(EglDeviceGLTest, ListsAtLeastOneDeviceAndNamesEachByItsIndex) {
    const auto listed = devices();
    ASSERT_GE(listed.size(), 1u);
    for (std::size_t i = 0; i < listed.size(); ++i) {
        const EglDeviceInfo& d = listed[i];
        std::cout << d.describe() << "; extensions: " << d.extensions << "\n";
        EXPECT_EQ(d.index, static_cast<int>(i));
        EXPECT_EQ(d.describe().rfind(format("{}: ", i), 0), 0u) << d.describe();
        EXPECT_EQ(d.software, contains(d.extensions, "EGL_MESA_device_software")) << d.describe();
    }
}

TEST(EglDeviceGLTest, EveryListedDeviceGivesAContextThatRenders) {
    for (const EglDeviceInfo& d : devices()) {
        expectRenders(onDevice(d.index), "EGL device " + d.describe());
        if (d.software) {
            auto context = EglContext::create(onDevice(d.index));
            ASSERT_TRUE(context.ok()) << context.error().message;
            EXPECT_TRUE(contains(context->info().renderer, "llvmpipe") ||
                        contains(context->info().renderer, "softpipe"))
                << d.describe() << " renders with " << context->info().renderer;
        }
    }
}

// The path of drivers without EGL_KHR_no_config_context (NVIDIA's 390 series),
// whose device displays have no window configs to match by default.
TEST(EglDeviceGLTest, AContextFromAConfigRendersOnEveryDeviceAndTheSurfacelessPlatform) {
    for (const EglDeviceInfo& d : devices()) {
        expectRenders(onDevice(d.index, true), "EGL device " + d.describe() + " with a config");
    }
    EglContextOptions surfaceless;
    surfaceless.withConfig = true;
    expectRenders(surfaceless, "the surfaceless platform with a config");
}

TEST(EglDeviceGLTest, AnIndexPastTheListNamesTheCountAndTheDevices) {
    const auto listed = devices();
    ASSERT_GE(listed.size(), 1u);
    const int past = static_cast<int>(listed.size());
    auto context = EglContext::create(onDevice(past));
    ASSERT_FALSE(context.ok());
    const std::string& message = context.error().message;
    EXPECT_TRUE(contains(message, format("EGL device {} was asked for; this EGL lists {} device", past, past)))
        << message;
    EXPECT_TRUE(contains(message, "(" + listed[0].describe())) << message;

    auto negative = EglContext::create(onDevice(-1));
    ASSERT_FALSE(negative.ok());
    EXPECT_EQ(negative.error().message, "EGL device -1 was asked for; device indices start at 0.");
}

TEST(EglDeviceGLTest, TheDeviceSettingTakesAWholeIndexOrNothing) {
    for (const char* none : {static_cast<const char*>(nullptr), ""}) {
        auto options = parseEglDeviceSetting(none);
        ASSERT_TRUE(options.ok()) << options.error().message;
        EXPECT_FALSE(options->device.has_value());
    }
    auto zero = parseEglDeviceSetting("0");
    ASSERT_TRUE(zero.ok()) << zero.error().message;
    EXPECT_EQ(zero->device, 0);
    auto twelve = parseEglDeviceSetting("12");
    ASSERT_TRUE(twelve.ok()) << twelve.error().message;
    EXPECT_EQ(twelve->device, 12);
    for (const std::string bad : {"abc", "-1", "1x", " 1", "1.0", "+1", "9999999999"}) {
        auto refused = parseEglDeviceSetting(bad.c_str());
        ASSERT_FALSE(refused.ok()) << bad;
        EXPECT_TRUE(contains(refused.error().message, "VOLFOCUS_EGL_DEVICE is \"" + bad +
                                                          "\"; it takes an EGL "
                                                          "device index from 0"))
            << refused.error().message;
        EXPECT_TRUE(contains(refused.error().message, "--list-gl-devices")) << refused.error().message;
    }
}

TEST(EglDeviceGLTest, TheEnvironmentChoosesTheDeviceAndUnsetLeavesTheSurfacelessPlatform) {
    const auto listed = devices();
    ASSERT_GE(listed.size(), 1u);
    {
        ScopedVariable bad("VOLFOCUS_EGL_DEVICE", "abc");
        auto context = EglContext::createFromEnvironment();
        ASSERT_FALSE(context.ok());
        EXPECT_TRUE(contains(context.error().message, "VOLFOCUS_EGL_DEVICE is \"abc\"")) << context.error().message;
    }
    {
        const std::string past = std::to_string(listed.size());
        ScopedVariable outside("VOLFOCUS_EGL_DEVICE", past.c_str());
        auto context = EglContext::createFromEnvironment();
        ASSERT_FALSE(context.ok());
        EXPECT_TRUE(contains(context.error().message, "EGL device " + past + " was asked for"))
            << context.error().message;
        EXPECT_TRUE(contains(context.error().message, "VOLFOCUS_EGL_DEVICE=" + past + " chose that device"))
            << context.error().message;
    }
    const int last = static_cast<int>(listed.size()) - 1;
    auto direct = EglContext::create(onDevice(last));
    ASSERT_TRUE(direct.ok()) << direct.error().message;
    {
        const std::string index = std::to_string(last);
        ScopedVariable chosen("VOLFOCUS_EGL_DEVICE", index.c_str());
        auto context = EglContext::createFromEnvironment();
        ASSERT_TRUE(context.ok()) << context.error().message;
        EXPECT_EQ(context->info().renderer, direct->info().renderer);
    }
    {
        ScopedVariable unset("VOLFOCUS_EGL_DEVICE", nullptr);
        auto context = EglContext::createFromEnvironment();
        ASSERT_TRUE(context.ok()) << context.error().message;
        auto surfaceless = EglContext::create();
        ASSERT_TRUE(surfaceless.ok()) << surfaceless.error().message;
        EXPECT_EQ(context->info().renderer, surfaceless->info().renderer);
    }
}

TEST(EglDeviceGLTest, TheCliListsEachDeviceWithTheRendererItGives) {
    const CommandRun r = runCli("", "--list-gl-devices");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    for (const EglDeviceInfo& d : devices()) {
        auto context = EglContext::create(onDevice(d.index));
        ASSERT_TRUE(context.ok()) << context.error().message;
        EXPECT_TRUE(contains(r.output, d.describe() + ": " + context->info().renderer + " (")) << r.output;
    }
}

TEST(EglDeviceGLTest, TheCliRendersOnTheDeviceTheEnvironmentNamesAndRefusesABadName) {
    const auto out = outputDirectory() / "cli-egl-device.png";
    const std::string render = "--phantom tiny --size 16x16 --frames 1 --out '" + out.string() + "'";
    const CommandRun onDevice0 = runCli("VOLFOCUS_EGL_DEVICE=0", render);
    ASSERT_EQ(onDevice0.exitCode, 0) << onDevice0.output;
    EXPECT_TRUE(contains(onDevice0.output, "GL renderer: ")) << onDevice0.output;

    const CommandRun bad = runCli("VOLFOCUS_EGL_DEVICE=-1", render);
    EXPECT_EQ(bad.exitCode, 1) << bad.output;
    EXPECT_TRUE(contains(bad.output, "volfocus-render: VOLFOCUS_EGL_DEVICE is \"-1\"")) << bad.output;
}

}  // namespace
}  // namespace volfocus::test
