#include "core/BurnedInText.h"

#include "core/Format.h"

#include <array>

namespace volfocus {
namespace {

constexpr int kGlyphWidth = 5, kGlyphHeight = 7, kAdvance = 6;

struct Glyph {
    char c;
    std::array<const char*, kGlyphHeight> rows;
};

// '#' is ink.
constexpr Glyph kFont[] = {
    {' ', {".....", ".....", ".....", ".....", ".....", ".....", "....."}},
    {'-', {".....", ".....", ".....", "#####", ".....", ".....", "....."}},
    {'.', {".....", ".....", ".....", ".....", ".....", ".##..", ".##.."}},
    {':', {".....", ".##..", ".##..", ".....", ".##..", ".##..", "....."}},
    {'/', {"....#", "...#.", "...#.", "..#..", ".#...", ".#...", "#...."}},
    {'(', {"...#.", "..#..", ".#...", ".#...", ".#...", "..#..", "...#."}},
    {')', {".#...", "..#..", "...#.", "...#.", "...#.", "..#..", ".#..."}},
    {'0', {".###.", "#...#", "#..##", "#.#.#", "##..#", "#...#", ".###."}},
    {'1', {"..#..", ".##..", "..#..", "..#..", "..#..", "..#..", ".###."}},
    {'2', {".###.", "#...#", "....#", "...#.", "..#..", ".#...", "#####"}},
    {'3', {"#####", "...#.", "..#..", "...#.", "....#", "#...#", ".###."}},
    {'4', {"...#.", "..##.", ".#.#.", "#..#.", "#####", "...#.", "...#."}},
    {'5', {"#####", "#....", "####.", "....#", "....#", "#...#", ".###."}},
    {'6', {"..##.", ".#...", "#....", "####.", "#...#", "#...#", ".###."}},
    {'7', {"#####", "....#", "...#.", "..#..", ".#...", ".#...", ".#..."}},
    {'8', {".###.", "#...#", "#...#", ".###.", "#...#", "#...#", ".###."}},
    {'9', {".###.", "#...#", "#...#", ".####", "....#", "...#.", ".##.."}},
    {'A', {".###.", "#...#", "#...#", "#####", "#...#", "#...#", "#...#"}},
    {'B', {"####.", "#...#", "#...#", "####.", "#...#", "#...#", "####."}},
    {'C', {".###.", "#...#", "#....", "#....", "#....", "#...#", ".###."}},
    {'D', {"###..", "#..#.", "#...#", "#...#", "#...#", "#..#.", "###.."}},
    {'E', {"#####", "#....", "#....", "####.", "#....", "#....", "#####"}},
    {'F', {"#####", "#....", "#....", "####.", "#....", "#....", "#...."}},
    {'G', {".###.", "#...#", "#....", "#.###", "#...#", "#...#", ".####"}},
    {'H', {"#...#", "#...#", "#...#", "#####", "#...#", "#...#", "#...#"}},
    {'I', {".###.", "..#..", "..#..", "..#..", "..#..", "..#..", ".###."}},
    {'J', {"..###", "...#.", "...#.", "...#.", "...#.", "#..#.", ".##.."}},
    {'K', {"#...#", "#..#.", "#.#..", "##...", "#.#..", "#..#.", "#...#"}},
    {'L', {"#....", "#....", "#....", "#....", "#....", "#....", "#####"}},
    {'M', {"#...#", "##.##", "#.#.#", "#.#.#", "#...#", "#...#", "#...#"}},
    {'N', {"#...#", "#...#", "##..#", "#.#.#", "#..##", "#...#", "#...#"}},
    {'O', {".###.", "#...#", "#...#", "#...#", "#...#", "#...#", ".###."}},
    {'P', {"####.", "#...#", "#...#", "####.", "#....", "#....", "#...."}},
    {'Q', {".###.", "#...#", "#...#", "#...#", "#.#.#", "#..#.", ".##.#"}},
    {'R', {"####.", "#...#", "#...#", "####.", "#.#..", "#..#.", "#...#"}},
    {'S', {".####", "#....", "#....", ".###.", "....#", "....#", "####."}},
    {'T', {"#####", "..#..", "..#..", "..#..", "..#..", "..#..", "..#.."}},
    {'U', {"#...#", "#...#", "#...#", "#...#", "#...#", "#...#", ".###."}},
    {'V', {"#...#", "#...#", "#...#", "#...#", "#...#", ".#.#.", "..#.."}},
    {'W', {"#...#", "#...#", "#...#", "#.#.#", "#.#.#", "#.#.#", ".#.#."}},
    {'X', {"#...#", "#...#", ".#.#.", "..#..", ".#.#.", "#...#", "#...#"}},
    {'Y', {"#...#", "#...#", ".#.#.", "..#..", "..#..", "..#..", "..#.."}},
    {'Z', {"#####", "....#", "...#.", "..#..", ".#...", "#....", "#####"}},
};

const Glyph* glyphFor(char c) {
    for (const Glyph& g : kFont)
        if (g.c == c) return &g;
    return nullptr;
}

bool inked(const Glyph& g, int gx, int gy) {
    return gx >= 0 && gy >= 0 && gx < kGlyphWidth && gy < kGlyphHeight && g.rows[gy][gx] == '#';
}

}  // namespace

int burnedInTextWidth(std::string_view text, int scale) {
    return (static_cast<int>(text.size()) * kAdvance + 1) * scale;
}
int burnedInTextHeight(int scale) { return (kGlyphHeight + 2) * scale; }

Result<void> burnInText(Image& picture, std::string_view text, int x, int y, int scale) {
    if (picture.channels != 3 && picture.channels != 4) {
        return Error{
            format("Text can be burned into RGB or RGBA pictures only, not one of {} channels.", picture.channels)};
    }
    if (scale < 1) return Error{format("The text's scale must be 1 or more, not {}.", scale)};
    for (char c : text) {
        if (!glyphFor(c)) return Error{format("The burned-in font has no '{}' (in \"{}\").", c, text)};
    }
    // In font pixels, with a one-pixel outline around the ink: the cell
    // (cx, cy) of the text box, (0, 0) being the outline's top left.
    const int cells = static_cast<int>(text.size()) * kAdvance + 1;
    auto ink = [&](int cx, int cy) {
        const int index = (cx - 1) / kAdvance;
        if (cx < 1 || index >= static_cast<int>(text.size())) return false;
        return inked(*glyphFor(text[static_cast<std::size_t>(index)]), (cx - 1) % kAdvance, cy - 1);
    };
    for (int cy = 0; cy < kGlyphHeight + 2; ++cy) {
        for (int cx = 0; cx < cells; ++cx) {
            bool outline = false;
            for (int dy = -1; dy <= 1 && !outline; ++dy)
                for (int dx = -1; dx <= 1 && !outline; ++dx) outline = ink(cx + dx, cy + dy);
            if (!outline) continue;
            const std::uint8_t value = ink(cx, cy) ? 255 : 0;
            for (int py = 0; py < scale; ++py) {
                const int row = y + cy * scale + py;
                if (row < 0 || row >= picture.height) continue;
                for (int px = 0; px < scale; ++px) {
                    const int column = x + cx * scale + px;
                    if (column < 0 || column >= picture.width) continue;
                    std::uint8_t* p = picture.row(row) + static_cast<std::size_t>(column) * picture.channels;
                    p[0] = p[1] = p[2] = value;
                    if (picture.channels == 4) p[3] = 255;
                }
            }
        }
    }
    return {};
}

}  // namespace volfocus
