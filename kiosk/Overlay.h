#pragma once
// The kiosk's 2D drawing on the GPU: filled and outlined rectangles, lines,
// textures, and text rendered by SDL_ttf (FreeType) with a Debian font into
// textures that are cached by string, size and colour.

#include "core/Result.h"
#include "kiosk/ui/ScreenLayout.h"
#include "render/GlObjects.h"

#include <SDL_ttf.h>
#include <glm/vec4.hpp>

#include <map>
#include <string>
#include <tuple>

namespace volfocus::kiosk {

inline constexpr const char* kDefaultFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
inline constexpr const char* kDefaultBoldFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf";

using ui::Rect;

enum class Align { Left, Centre, Right };

class Overlay {
public:
    static Result<Overlay> create(const std::string& fontPath, const std::string& boldFontPath);
    Overlay(Overlay&&) noexcept;
    Overlay& operator=(Overlay&&) noexcept;
    ~Overlay();

    // Starts a frame over the whole window (default framebuffer).
    void begin(int width, int height);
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
    void endFrame();  // drops text textures unused for a while

private:
    Overlay() = default;
    struct CachedText {
        render::Texture texture;
        int width = 0, height = 0;
        int lastFrame = 0;
    };
    TTF_Font* font(int px, bool bold);
    CachedText* cached(const std::string& s, int px, bool bold);
    void quad(const Rect& r, glm::vec4 colour, GLuint texture);
    void release();

    render::Program program_;
    render::VertexArray vao_;
    render::Buffer vbo_;
    GLint viewportLoc_ = -1, colourLoc_ = -1, texturedLoc_ = -1, textureLoc_ = -1;
    std::string fontPath_, boldPath_;
    std::map<std::pair<int, bool>, TTF_Font*> fonts_;
    std::map<std::tuple<std::string, int, bool>, CachedText> texts_;
    std::map<std::string, CachedText> images_;  // by path; a failed read is kept as an empty texture
    int frame_ = 0;
    int width_ = 1, height_ = 1;
};

} // namespace volfocus::kiosk
