#pragma once
// The kiosk's 2D drawing on the GPU: filled and outlined rectangles, lines,
// textures, and text rendered by SDL_ttf (FreeType) with a Debian font into
// textures that are cached by string, size and weight (a bounded cache).
//
// Quads are batched: they collect in one vertex array (colour per vertex)
// and go to GL in one upload and one draw when the texture changes, before
// other GL work (flush) and at the end of the frame. A buffer update and
// draw per quad would make llvmpipe flush its binning scene every quad (a
// buffer a queued scene still reads is written): some 600 scenes a frame,
// whose churn on the rasterizer threads raises the malloc heap's high-water
// mark (bench/README.md, the kiosk soak).

#include "core/Result.h"
#include "kiosk/ui/ScreenLayout.h"
#include "render/GlObjects.h"

#include <SDL_ttf.h>
#include <glm/vec4.hpp>

#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

namespace volfocus::kiosk {

inline constexpr const char* kDefaultFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
inline constexpr const char* kDefaultBoldFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf";

using ui::Rect;

enum class Align { Left, Centre, Right };

class UiPainter {
public:
    static Result<UiPainter> create(const std::string& fontPath, const std::string& boldFontPath);

    // Starts a frame over the whole window (default framebuffer).
    void begin(int width, int height);
    // Draws what is batched; call before any other GL work in the frame.
    void flush();
    void fill(const Rect& r, glm::vec4 colour);
    void outline(const Rect& r, glm::vec4 colour, double thickness);
    void line(glm::dvec2 a, glm::dvec2 b, glm::vec4 colour, double thickness);
    void texture(GLuint texture, const Rect& r, glm::vec4 tint = glm::vec4(1.0f));
    // A PNG file (a case thumbnail) drawn into `r` keeping its aspect;
    // false when it cannot be read. Loaded once and kept.
    bool image(const std::string& path, const Rect& r);
    // Text of the given pixel height; anchored at (x, y) top, aligned
    // horizontally. Returns its width. A dark backdrop keeps it readable
    // over any image.
    double text(const std::string& s, double x, double y, double px, glm::vec4 colour, Align align = Align::Left,
                bool bold = false, bool backdrop = false);
    double textWidth(const std::string& s, double px, bool bold = false);
    void endFrame();  // flushes; drops text textures unused for a while

    std::size_t cachedTexts() const { return texts_.size(); }
    static constexpr std::size_t kMaxCachedTexts = 256;

private:
    UiPainter() = default;
    struct FontCloser {
        void operator()(TTF_Font* f) const { TTF_CloseFont(f); }
    };
    struct Vertex {
        float x, y, u, v, textured;
        float r, g, b, a;
    };
    struct CachedText {
        render::Texture texture;
        int width = 0, height = 0;
        int lastFrame = 0;
    };
    TTF_Font* font(int px, bool bold);
    CachedText* cached(const std::string& s, int px, bool bold);
    void quad(const Rect& r, glm::vec4 colour, GLuint texture);

    render::Program program_;
    render::VertexArray vao_;
    render::Buffer vbo_;
    GLint viewportLoc_ = -1, textureLoc_ = -1;
    std::string fontPath_, boldPath_;
    std::map<std::pair<int, bool>, std::unique_ptr<TTF_Font, FontCloser>> fonts_;
    std::map<std::tuple<std::string, int, bool>, CachedText> texts_;
    std::map<std::string, CachedText> images_;  // by path; a failed read is kept as an empty texture
    std::vector<Vertex> batch_;                 // six vertices a quad; capacity kept
    GLuint batchTexture_ = 0;                   // the texture of the batch's textured quads
    int frame_ = 0;
    int width_ = 1, height_ = 1;
};

}  // namespace volfocus::kiosk
