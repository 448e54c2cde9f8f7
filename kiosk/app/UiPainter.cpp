#include "kiosk/app/UiPainter.h"

#include "core/Format.h"
#include "io/PngImage.h"
#include "render/ShaderProgram.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace volfocus::kiosk {

namespace {
constexpr int kTextCacheFrames = 120;
}

Result<UiPainter> UiPainter::create(const std::string& fontPath, const std::string& boldFontPath) {
    if (!TTF_WasInit() && TTF_Init() != 0)
        return Error{volfocus::format("SDL_ttf does not start: {}.", TTF_GetError())};
    UiPainter o;
    o.fontPath_ = fontPath;
    o.boldPath_ = boldFontPath;
    if (!o.font(20, false)) return Error{volfocus::format("Cannot open the font {}: {}.", fontPath, TTF_GetError())};
    auto program = render::buildProgram("ui-painter.vert.glsl", "ui-painter.frag.glsl", {});
    if (!program) return program.error();
    o.program_ = std::move(program.value());
    o.viewportLoc_ = glGetUniformLocation(o.program_.id(), "uViewport");
    o.textureLoc_ = glGetUniformLocation(o.program_.id(), "uTexture");
    o.vao_ = render::makeVertexArray();
    o.vbo_ = render::makeBuffer();
    glBindVertexArray(o.vao_.id());
    glBindBuffer(GL_ARRAY_BUFFER, o.vbo_.id());
    constexpr auto stride = static_cast<GLsizei>(sizeof(Vertex));
    // GL's offset-as-pointer convention for the attribute offsets.
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(offsetof(Vertex, x)));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(offsetof(Vertex, u)));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(offsetof(Vertex, r)));
    glBindVertexArray(0);
    o.batch_.reserve(6 * 1024);
    return o;
}

TTF_Font* UiPainter::font(int px, bool bold) {
    const auto key = std::make_pair(px, bold);
    auto it = fonts_.find(key);
    if (it != fonts_.end()) return it->second.get();
    TTF_Font* f = TTF_OpenFont((bold ? boldPath_ : fontPath_).c_str(), px);
    if (!f && bold) f = TTF_OpenFont(fontPath_.c_str(), px);
    if (f) fonts_[key].reset(f);
    return f;
}

UiPainter::CachedText* UiPainter::cached(const std::string& s, int px, bool bold) {
    const auto key = std::make_tuple(s, px, bold);
    auto it = texts_.find(key);
    if (it != texts_.end()) {
        it->second.lastFrame = frame_;
        return &it->second;
    }
    TTF_Font* f = font(px, bold);
    if (!f || s.empty()) return nullptr;
    SDL_Surface* rendered = TTF_RenderUTF8_Blended(f, s.c_str(), SDL_Color{255, 255, 255, 255});
    if (!rendered) return nullptr;
    SDL_Surface* rgba = SDL_ConvertSurfaceFormat(rendered, SDL_PIXELFORMAT_ABGR8888, 0);
    SDL_FreeSurface(rendered);
    if (!rgba) return nullptr;
    CachedText t;
    t.texture = render::makeTexture();
    t.width = rgba->w;
    t.height = rgba->h;
    t.lastFrame = frame_;
    glBindTexture(GL_TEXTURE_2D, t.texture.id());
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glPixelStorei(GL_UNPACK_ROW_LENGTH, rgba->pitch / 4);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, rgba->w, rgba->h, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba->pixels);
    glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    SDL_FreeSurface(rgba);
    return &texts_.emplace(key, std::move(t)).first->second;
}

void UiPainter::begin(int width, int height) {
    flush();
    width_ = std::max(width, 1);
    height_ = std::max(height, 1);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, width_, height_);
}

void UiPainter::quad(const Rect& r, glm::vec4 colour, GLuint texture) {
    // A textured quad of another texture than the batch's ends the batch;
    // flat quads join any batch.
    if (texture != 0 && batchTexture_ != 0 && texture != batchTexture_) flush();
    if (texture != 0) batchTexture_ = texture;
    const float x0 = static_cast<float>(r.x), y0 = static_cast<float>(r.y);
    const float x1 = static_cast<float>(r.x + r.w), y1 = static_cast<float>(r.y + r.h);
    const float t = texture != 0 ? 1.0f : 0.0f;
    auto vertex = [&](float x, float y, float u, float v) {
        batch_.push_back({x, y, u, v, t, colour.r, colour.g, colour.b, colour.a});
    };
    vertex(x0, y0, 0, 0), vertex(x1, y0, 1, 0), vertex(x0, y1, 0, 1);
    vertex(x0, y1, 0, 1), vertex(x1, y0, 1, 0), vertex(x1, y1, 1, 1);
}

void UiPainter::flush() {
    if (batch_.empty()) return;
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, width_, height_);
    glDisable(GL_DEPTH_TEST);
    glEnable(GL_BLEND);
    glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    glUseProgram(program_.id());
    glUniform2f(viewportLoc_, static_cast<float>(width_), static_cast<float>(height_));
    glUniform1i(textureLoc_, 0);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, batchTexture_);
    glBindVertexArray(vao_.id());
    glBindBuffer(GL_ARRAY_BUFFER, vbo_.id());
    // New storage of just the batch's size each batch (orphaning), so GL
    // never waits for, nor flushes, a draw that still reads the previous
    // one; the old storage lives until that draw is done, so it is kept
    // small (the batch's whole capacity, 220 kB, would put 6 MB a frame in
    // flight).
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(batch_.size() * sizeof(Vertex)), batch_.data(),
                 GL_STREAM_DRAW);
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(batch_.size()));
    glBindVertexArray(0);
    batch_.clear();
    batchTexture_ = 0;
}

void UiPainter::fill(const Rect& r, glm::vec4 colour) { quad(r, colour, 0); }

void UiPainter::outline(const Rect& r, glm::vec4 colour, double t) {
    fill({r.x, r.y, r.w, t}, colour);
    fill({r.x, r.y + r.h - t, r.w, t}, colour);
    fill({r.x, r.y + t, t, r.h - 2 * t}, colour);
    fill({r.x + r.w - t, r.y + t, t, r.h - 2 * t}, colour);
}

void UiPainter::line(glm::dvec2 a, glm::dvec2 b, glm::vec4 colour, double t) {
    // Axis-aligned lines are what the overlays need (slice axes); others are
    // drawn as a run of small squares.
    if (std::abs(a.x - b.x) < 0.5 || std::abs(a.y - b.y) < 0.5) {
        const double x = std::min(a.x, b.x) - 0.5 * t * (std::abs(a.x - b.x) < 0.5);
        const double y = std::min(a.y, b.y) - 0.5 * t * (std::abs(a.y - b.y) < 0.5);
        fill({x, y, std::max(std::abs(a.x - b.x), t), std::max(std::abs(a.y - b.y), t)}, colour);
        return;
    }
    const double length = glm::distance(a, b);
    const int n = static_cast<int>(std::ceil(length / std::max(t, 1.0)));
    for (int i = 0; i <= n; ++i) {
        const glm::dvec2 p = a + (b - a) * (static_cast<double>(i) / n);
        fill({p.x - 0.5 * t, p.y - 0.5 * t, t, t}, colour);
    }
}

void UiPainter::texture(GLuint tex, const Rect& r, glm::vec4 tint) { quad(r, tint, tex); }

bool UiPainter::image(const std::string& path, const Rect& r) {
    auto it = images_.find(path);
    if (it == images_.end()) {
        CachedText t;
        if (auto png = io::readPng(path, 4)) {
            t.texture = render::makeTexture();
            t.width = png->width;
            t.height = png->height;
            glBindTexture(GL_TEXTURE_2D, t.texture.id());
            glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
            glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, png->width, png->height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                         png->pixels.data());
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        }
        it = images_.emplace(path, std::move(t)).first;
    }
    if (!it->second.texture || it->second.height == 0) return false;
    const double aspect = double(it->second.width) / it->second.height;
    double w = r.w, h = r.w / aspect;
    if (h > r.h) {
        h = r.h;
        w = r.h * aspect;
    }
    quad({r.x + 0.5 * (r.w - w), r.y + 0.5 * (r.h - h), w, h}, glm::vec4(1.0f), it->second.texture.id());
    return true;
}

double UiPainter::textWidth(const std::string& s, double px, bool bold) {
    const CachedText* t = cached(s, std::max(6, static_cast<int>(std::lround(px))), bold);
    return t ? t->width : 0.0;
}

double UiPainter::text(const std::string& s, double x, double y, double px, glm::vec4 colour, Align align, bool bold,
                       bool backdrop) {
    const CachedText* t = cached(s, std::max(6, static_cast<int>(std::lround(px))), bold);
    if (!t) return 0.0;
    double left = x;
    if (align == Align::Centre) left = x - 0.5 * t->width;
    if (align == Align::Right) left = x - t->width;
    const Rect r{std::round(left), std::round(y), double(t->width), double(t->height)};
    if (backdrop) fill({r.x - 3, r.y, r.w + 6, r.h}, glm::vec4(0, 0, 0, 0.6f));
    quad(r, colour, t->texture.id());
    return t->width;
}

void UiPainter::endFrame() {
    flush();
    ++frame_;
    for (auto it = texts_.begin(); it != texts_.end();) {
        it = frame_ - it->second.lastFrame > kTextCacheFrames ? texts_.erase(it) : std::next(it);
    }
    // A frame that shows many new strings (a value changing every frame, a
    // long list) must not grow the cache without bound: the least recently
    // used go first.
    while (texts_.size() > kMaxCachedTexts) {
        auto oldest = texts_.begin();
        for (auto it = texts_.begin(); it != texts_.end(); ++it)
            if (it->second.lastFrame < oldest->second.lastFrame) oldest = it;
        texts_.erase(oldest);
    }
}

}  // namespace volfocus::kiosk
