#pragma once
// RAII for every OpenGL ES object: one move-only owner per name, deleted
// when the owner goes. The context must be current when an owner is
// created or destroyed. Every owner counts itself in liveGlObjects(), so
// that a long run can show that it does not leak GL names (the soak test).

#include <GLES3/gl3.h>

#include <utility>

namespace volfocus::render {

enum class GlKind { Texture, Buffer, Framebuffer, Renderbuffer, VertexArray, Shader, Program };

inline constexpr int kGlKindCount = 7;
const char* toString(GlKind kind);  // "textures", "buffers", ...

void deleteGlObject(GlKind kind, GLuint id);
void countGlObjectCreated(GlKind kind);

// Names owned right now, per kind (indexed by GlKind), over all contexts.
struct GlObjectCounts {
    long live[kGlKindCount] = {};
    long operator[](GlKind kind) const { return live[static_cast<int>(kind)]; }
};
GlObjectCounts liveGlObjects();

template <GlKind K>
class GlObject {
public:
    GlObject() = default;
    explicit GlObject(GLuint id) : id_(id) {
        if (id_ != 0) countGlObjectCreated(K);
    }
    GlObject(GlObject&& other) noexcept : id_(std::exchange(other.id_, 0)) {}
    GlObject& operator=(GlObject&& other) noexcept {
        if (this != &other) {
            reset();
            id_ = std::exchange(other.id_, 0);
        }
        return *this;
    }
    GlObject(const GlObject&) = delete;
    GlObject& operator=(const GlObject&) = delete;
    ~GlObject() { reset(); }

    GLuint id() const { return id_; }
    explicit operator bool() const { return id_ != 0; }
    void reset() {
        if (id_ != 0) deleteGlObject(K, std::exchange(id_, 0));
    }

private:
    GLuint id_ = 0;
};

using Texture = GlObject<GlKind::Texture>;
using Buffer = GlObject<GlKind::Buffer>;
using Framebuffer = GlObject<GlKind::Framebuffer>;
using Renderbuffer = GlObject<GlKind::Renderbuffer>;
using VertexArray = GlObject<GlKind::VertexArray>;
using Shader = GlObject<GlKind::Shader>;
using Program = GlObject<GlKind::Program>;

Texture makeTexture();
Buffer makeBuffer();
Framebuffer makeFramebuffer();
Renderbuffer makeRenderbuffer();
VertexArray makeVertexArray();

// The name of the first pending GL error, or nullptr when there is none;
// clears every pending error.
const char* takeGlError();

}  // namespace volfocus::render
