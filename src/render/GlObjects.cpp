#include "render/GlObjects.h"

#include <atomic>

namespace volfocus::render {

namespace {
std::atomic<long> live[kGlKindCount];
}

const char* toString(GlKind kind) {
    switch (kind) {
    case GlKind::Texture: return "textures";
    case GlKind::Buffer: return "buffers";
    case GlKind::Framebuffer: return "framebuffers";
    case GlKind::Renderbuffer: return "renderbuffers";
    case GlKind::VertexArray: return "vertex arrays";
    case GlKind::Shader: return "shaders";
    case GlKind::Program: return "programs";
    }
    return "?";
}

void countGlObjectCreated(GlKind kind) { live[static_cast<int>(kind)].fetch_add(1, std::memory_order_relaxed); }

GlObjectCounts liveGlObjects() {
    GlObjectCounts c;
    for (int k = 0; k < kGlKindCount; ++k) c.live[k] = live[k].load(std::memory_order_relaxed);
    return c;
}

void deleteGlObject(GlKind kind, GLuint id) {
    live[static_cast<int>(kind)].fetch_sub(1, std::memory_order_relaxed);
    switch (kind) {
    case GlKind::Texture: glDeleteTextures(1, &id); break;
    case GlKind::Buffer: glDeleteBuffers(1, &id); break;
    case GlKind::Framebuffer: glDeleteFramebuffers(1, &id); break;
    case GlKind::Renderbuffer: glDeleteRenderbuffers(1, &id); break;
    case GlKind::VertexArray: glDeleteVertexArrays(1, &id); break;
    case GlKind::Shader: glDeleteShader(id); break;
    case GlKind::Program: glDeleteProgram(id); break;
    }
}

namespace {

// The glGen* functions share one signature: one factory for every kind.
template <GlKind K>
GlObject<K> generate(void (*glGen)(GLsizei, GLuint*)) {
    GLuint id = 0;
    glGen(1, &id);
    return GlObject<K>(id);
}

}  // namespace

Texture makeTexture() { return generate<GlKind::Texture>(glGenTextures); }
Buffer makeBuffer() { return generate<GlKind::Buffer>(glGenBuffers); }
Framebuffer makeFramebuffer() { return generate<GlKind::Framebuffer>(glGenFramebuffers); }
Renderbuffer makeRenderbuffer() { return generate<GlKind::Renderbuffer>(glGenRenderbuffers); }
VertexArray makeVertexArray() { return generate<GlKind::VertexArray>(glGenVertexArrays); }

const char* takeGlError() {
    const char* first = nullptr;
    for (GLenum e = glGetError(); e != GL_NO_ERROR; e = glGetError()) {
        if (first != nullptr) continue;
        switch (e) {
        case GL_INVALID_ENUM: first = "GL_INVALID_ENUM"; break;
        case GL_INVALID_VALUE: first = "GL_INVALID_VALUE"; break;
        case GL_INVALID_OPERATION: first = "GL_INVALID_OPERATION"; break;
        case GL_INVALID_FRAMEBUFFER_OPERATION: first = "GL_INVALID_FRAMEBUFFER_OPERATION"; break;
        case GL_OUT_OF_MEMORY: first = "GL_OUT_OF_MEMORY"; break;
        default: first = "an unknown GL error"; break;
        }
    }
    return first;
}

}  // namespace volfocus::render
