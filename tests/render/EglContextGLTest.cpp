// The headless context, the RAII owners and the read-back, on a real GL.
#include "RenderTestSupport.h"

#include "render/GlObjects.h"
#include "render/RenderTarget.h"

#include <gtest/gtest.h>

namespace volfocus::test {
namespace {

using namespace volfocus::render;

TEST(EglContextGLTest, GivesAnOpenGlEs3ContextAndNamesTheRenderer) {
    const GlInfo& info = glContext().info();
    EXPECT_FALSE(info.renderer.empty());
    EXPECT_EQ(info.version.rfind("OpenGL ES 3.", 0), 0u) << info.version;
    GLint major = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &major);
    EXPECT_GE(major, 3);
}

TEST(EglContextGLTest, ExtensionLookupMatchesWholeNamesOnly) {
    const GlInfo& info = glContext().info();
    ASSERT_FALSE(info.extensions.empty());
    const std::string first = info.extensions.substr(0, info.extensions.find(' '));
    EXPECT_TRUE(info.hasExtension(first));
    EXPECT_FALSE(info.hasExtension(first.substr(0, first.size() - 1)));
    EXPECT_FALSE(info.hasExtension("GL_VOLFOCUS_no_such_extension"));
}

TEST(EglContextGLTest, ReadBackPutsTheTopRowFirst) {
    glContext();
    auto target = RenderTarget::create(8, 6);
    ASSERT_TRUE(target.ok()) << target.error().message;
    target->bind();
    glClearColor(0.0f, 0.0f, 1.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    // GL's y runs up: the scissor box of the top two rows is y = 4..5.
    glEnable(GL_SCISSOR_TEST);
    glScissor(0, 4, 8, 2);
    glClearColor(1.0f, 0.0f, 0.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    glDisable(GL_SCISSOR_TEST);
    auto image = target->read();
    ASSERT_TRUE(image.ok()) << image.error().message;
    ASSERT_EQ(image->channels, 4);
    for (int y = 0; y < 6; ++y) {
        const std::uint8_t* p = image->row(y) + 3 * 4;
        EXPECT_EQ(p[0], y < 2 ? 255 : 0) << "row " << y;
        EXPECT_EQ(p[2], y < 2 ? 0 : 255) << "row " << y;
        EXPECT_EQ(p[3], 255);
    }
}

TEST(EglContextGLTest, OwnersDeleteTheirObjects) {
    glContext();
    GLuint name = 0;
    {
        Texture texture = makeTexture();
        name = texture.id();
        glBindTexture(GL_TEXTURE_2D, name);
        EXPECT_EQ(glIsTexture(name), GL_TRUE);
        Texture moved = std::move(texture);
        EXPECT_EQ(texture.id(), 0u);
        EXPECT_EQ(moved.id(), name);
        glBindTexture(GL_TEXTURE_2D, 0);
    }
    EXPECT_EQ(glIsTexture(name), GL_FALSE);
    Framebuffer fb = makeFramebuffer();
    const GLuint fbName = fb.id();
    glBindFramebuffer(GL_FRAMEBUFFER, fbName);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    fb.reset();
    EXPECT_EQ(glIsFramebuffer(fbName), GL_FALSE);
}

TEST(EglContextGLTest, RefusesImpossibleTargetSizes) {
    glContext();
    auto zero = RenderTarget::create(0, 10);
    ASSERT_FALSE(zero.ok());
    EXPECT_NE(zero.error().message.find("0 x 10"), std::string::npos) << zero.error().message;
    EXPECT_FALSE(RenderTarget::create(1 << 20, 4).ok());
}

}  // namespace
}  // namespace volfocus::test
