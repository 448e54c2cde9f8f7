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

Texture makeTexture() {
    GLuint id = 0;
    glGenTextures(1, &id);
    return Texture(id);
}

Buffer makeBuffer() {
    GLuint id = 0;
    glGenBuffers(1, &id);
    return Buffer(id);
}

Framebuffer makeFramebuffer() {
    GLuint id = 0;
    glGenFramebuffers(1, &id);
    return Framebuffer(id);
}

Renderbuffer makeRenderbuffer() {
    GLuint id = 0;
    glGenRenderbuffers(1, &id);
    return Renderbuffer(id);
}

VertexArray makeVertexArray() {
    GLuint id = 0;
    glGenVertexArrays(1, &id);
    return VertexArray(id);
}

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

} // namespace volfocus::render
