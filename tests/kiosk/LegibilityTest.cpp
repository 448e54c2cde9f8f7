// What the surgeon reads from the sterile field (the mode line, the
// orientation letters, DISTORTED - NOT TO SCALE) has a cap height of at
// least 20 arcminutes at 3 m on a 55-inch 16:9 wall display: 17.5 mm, 28 px
// at 1080 lines, 55 px at 2160. Measured on the font the kiosk draws with
// (SDL_ttf, DejaVu Sans Bold: the cap height of 'H' as FreeType renders it at
// the layout's size), and checked to fit the rows the layout gives it.
#include "kiosk/ui/ModeMenu.h"
#include "kiosk/ui/ScreenLayout.h"

#include <SDL_ttf.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

using namespace volfocus::ui;

namespace {

constexpr const char* kBoldFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf";

struct Display {
    int width, height;
    int minCapPx;  // 20' at 3 m on a 55-inch 16:9 panel of this many lines
};
constexpr Display kWallDisplays[] = {{1920, 1080, 28}, {3840, 2160, 55}};

// The font as UiPainter opens it: the size rounded to whole pixels.
struct Font {
    explicit Font(double px) : size(static_cast<int>(std::lround(px))) {
        if (!TTF_WasInit()) TTF_Init();
        font = TTF_OpenFont(kBoldFont, size);
    }
    ~Font() {
        if (font) TTF_CloseFont(font);
    }
    Font(const Font&) = delete;
    Font& operator=(const Font&) = delete;
    int capPx() const {
        int minx = 0, maxx = 0, miny = 0, maxy = 0, advance = 0;
        return TTF_GlyphMetrics(font, 'H', &minx, &maxx, &miny, &maxy, &advance) == 0 ? maxy : 0;
    }
    int lineHeight() const { return TTF_FontHeight(font); }
    int size;
    TTF_Font* font = nullptr;
};

double arcminutes(double mm) { return std::atan(mm / kReadingDistanceMm) * 180.0 / std::numbers::pi * 60.0; }

}  // namespace

TEST(LegibilityTest, TheMinimumCapHeightIsTwentyArcminutesAtThreeMetresOnA55InchPanel) {
    const double capMm = kReadingDistanceMm * std::tan(kMinCapArcminutes / 60.0 * std::numbers::pi / 180.0);
    EXPECT_NEAR(capMm, 17.5, 0.05);
    for (const Display& d : kWallDisplays)
        EXPECT_NEAR(capMm / (kWallDisplayHeightMm / d.height), d.minCapPx, 0.6) << d.height << " lines";
}

TEST(LegibilityTest, ModeLineLettersDistortionMarkAndNoticesAreReadableFromThreeMetresAt1080pAnd4K) {
    for (const Display& d : kWallDisplays) {
        const ScreenLayout l = computeLayout(d.width, d.height, Layout{});
        for (auto [what, px] : {std::pair{"mode line", l.modeLinePx}, std::pair{"orientation letters", l.letterPx},
                                std::pair{"distortion mark", l.markPx}, std::pair{"notice", l.noticePx}}) {
            const Font f(px);
            ASSERT_NE(f.font, nullptr) << kBoldFont << ": " << TTF_GetError();
            const double mm = f.capPx() * kWallDisplayHeightMm / d.height;
            EXPECT_GE(f.capPx(), d.minCapPx) << what << " at " << d.width << "x" << d.height;
            EXPECT_GE(f.size * kCapHeightEm, d.minCapPx) << what << ": DejaVu's cap height is 0.729 em";
            EXPECT_GE(arcminutes(mm), kMinCapArcminutes) << what;
            std::printf("%dx%d %s: font %d px, cap %d px, %.1f mm, %.1f arcminutes at 3 m on 55 inches\n", d.width,
                        d.height, what, f.size, f.capPx(), mm, arcminutes(mm));
        }
    }
}

// The mode menu is read from 3 m like the mode line, and every title and
// mode fits its item at that size, so the painter need not shrink any
// (kiosk/app/KioskScreens.cpp: the arrow, a space, the name; titles bold,
// a group's modes regular and indented by half an em).
TEST(LegibilityTest, TheModeMenuIsReadFromThreeMetresAndEveryNameFitsItsItem) {
    constexpr const char* kRegularFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
    for (const Display& d : kWallDisplays) {
        const ScreenLayout l = computeLayout(d.width, d.height, Layout{});
        const MenuLayout menu =
            menuLayout(l, ModeMenu{.open = true, .group = std::nullopt, .armed = true}, Mode::Rotate, Scene{});
        const Font bold(menu.px);
        EXPECT_GE(bold.capPx(), d.minCapPx) << d.width << "x" << d.height;
        TTF_Font* regular = TTF_OpenFont(kRegularFont, bold.size);
        ASSERT_NE(regular, nullptr) << kRegularFont << ": " << TTF_GetError();
        const double room = menu.items[0].rect.w - 0.5 * menu.px;
        auto width = [](TTF_Font* font, const std::string& text) {
            int w = 0, h = 0;
            TTF_SizeUTF8(font, text.c_str(), &w, &h);
            return w;
        };
        for (const ModeGroup& group : modeGroups()) {
            EXPECT_LE(width(bold.font, std::string("\u25B2 ") + group.name), room) << group.name;
            for (const auto& mode : group.modes) {
                if (!mode) continue;
                EXPECT_LE(width(bold.font, std::string("\u25B2 ") + toString(*mode)), room) << toString(*mode);
                EXPECT_LE(width(regular, std::string("\u25B2 ") + toString(*mode)), room - 0.5 * menu.px)
                    << toString(*mode) << " in its group's list";
            }
        }
        for (const char* label :
             {"Effects off", "Effects on", "No effects on", "Focus here", "Close menu", "All groups"})
            EXPECT_LE(width(bold.font, label), menu.centre.w - 0.5 * menu.px) << label;
        TTF_CloseFont(regular);
    }
}

// The bigger texts fit their rows: the mode line above the buttons, the
// mark in the header, nothing over the panes.
TEST(LegibilityTest, TheReadableTextsFitTheirRowsOnEverySupportedScreen) {
    for (auto [w, h] : {std::pair{1920, 1080}, std::pair{3840, 2160}, std::pair{1280, 720}, std::pair{2560, 1440},
                        std::pair{1920, 1200}, std::pair{1280, 1024}, std::pair{1080, 1920}, std::pair{320, 240}}) {
        const ScreenLayout l = computeLayout(w, h, Layout{});
        const Font mode(l.modeLinePx), mark(l.markPx);
        EXPECT_LE(mode.lineHeight(), l.modeLine.h) << w << "x" << h;
        EXPECT_LE(mark.lineHeight(), l.header.h) << w << "x" << h;
        EXPECT_EQ(l.modeLine.y, l.toolbar.y);
        for (const ScreenButton& b : l.buttons) {
            EXPECT_GE(b.rect.y, l.modeLine.y + l.modeLine.h) << "buttons below the mode line";
            EXPECT_LE(b.rect.y + b.rect.h, h);
        }
        for (const auto& pane : l.panes) {
            ASSERT_TRUE(pane.has_value());
            EXPECT_GE(pane->y, l.header.h);
            EXPECT_LE(pane->y + pane->h, l.toolbar.y);
            // The letters at the top and bottom of a pane leave it room.
            EXPECT_LE(2 * 1.3 * l.letterPx, 0.5 * pane->h) << w << "x" << h;
        }
    }
}

// Case select: the highlighted case's import warnings, at the mode line's
// size, get a heading and at least three lines between the tiles and the
// toolbar, and at least one row of tiles stays above them.
TEST(LegibilityTest, TheCaseNotesHoldAHeadingAndThreeLinesBelowTheTiles) {
    for (auto [w, h] : {std::pair{1920, 1080}, std::pair{3840, 2160}, std::pair{1280, 720}, std::pair{2560, 1440},
                        std::pair{1920, 1200}, std::pair{1280, 1024}}) {
        const ScreenLayout l = computeLayout(w, h, Layout{});
        const Font notes(l.modeLinePx);
        EXPECT_GE(l.caseNotes.h, 4 * 1.2 * l.modeLinePx) << w << "x" << h;
        EXPECT_GE(l.caseNotes.h, 4 * notes.lineHeight()) << w << "x" << h;
        EXPECT_EQ(l.caseNotes.y + l.caseNotes.h, l.toolbar.y);
        const TileGrid grid = caseTiles(l, 12);
        ASSERT_FALSE(grid.tiles.empty());
        for (const Rect& t : grid.tiles) EXPECT_LE(t.y + t.h, l.caseNotes.y) << w << "x" << h;
    }
}
