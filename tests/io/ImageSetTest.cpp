#include "io/ImageSet.h"

#include "TempDir.h"
#include "io/JpegImage.h"
#include "io/PngImage.h"

#include <gtest/gtest.h>

#include <fstream>

namespace volfocus::io {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

bool mentions(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// Image n of a set: a smooth pattern that differs from slice to slice.
Image slice(int n, int width = 20, int height = 16) {
    Image image = Image::blank(width, height, 1);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) image.row(y)[x] = static_cast<std::uint8_t>((4 * x + 3 * y + 17 * n) % 256);
    return image;
}

void writePngSet(const fs::path& dir, const std::string& base, int first, int last, int digits,
                 const std::string& suffix = ".png") {
    for (int n = first; n <= last; ++n) {
        char number[16];
        std::snprintf(number, sizeof number, "%0*d", digits, n);
        ASSERT_TRUE(writePng(dir / (base + number + suffix), slice(n)).ok());
    }
}

TEST(ImageSetTest, FindsTheUnbrokenRunAroundTheChosenImage) {
    TempDir dir;
    writePngSet(dir.path(), "img_", 0, 11, 3);
    writePngSet(dir.path(), "img_", 20, 20, 3);  // after a gap: not part of the set
    writePngSet(dir.path(), "other_", 0, 5, 3);  // another base name
    auto read = readImageSet(dir / "img_005.png");
    ASSERT_TRUE(read.ok()) << read.error().message;
    EXPECT_EQ(read->set.first, 0);
    EXPECT_EQ(read->set.last, 11);
    EXPECT_EQ(read->volume.dimensions(), glm::ivec3(20, 16, 12));
    for (int n = 0; n <= 11; ++n) {
        const Image expected = slice(n);
        for (int y = 0; y < 16; ++y)
            for (int x = 0; x < 20; ++x) ASSERT_EQ(read->volume.at(x, y, n), expected.row(y)[x]) << n;
    }
    EXPECT_TRUE(std::any_of(read->warnings.begin(), read->warnings.end(),
                            [](const std::string& w) { return mentions(w, "1 mm was assumed"); }));
}

TEST(ImageSetTest, PlainAndPaddedNumbersAreOrderedByValue) {
    TempDir plain;
    writePngSet(plain.path(), "slice", 1, 12, 0);  // slice1 ... slice12: slice10 sorts before slice2 by name
    auto a = readImageSet(plain / "slice7.png");
    ASSERT_TRUE(a.ok()) << a.error().message;
    EXPECT_EQ(a->volume.dimensions().z, 12);
    EXPECT_EQ(a->volume.at(0, 0, 9), slice(10).row(0)[0]);

    TempDir padded;
    writePngSet(padded.path(), "ct", 98, 102, 3);  // ct098 ... ct102
    auto b = readImageSet(padded / "ct101.png");
    ASSERT_TRUE(b.ok()) << b.error().message;
    EXPECT_EQ(b->set.first, 98);
    EXPECT_EQ(b->set.last, 102);
}

TEST(ImageSetTest, JpegSetsAreReadAsGrey) {
    TempDir dir;
    for (int n = 0; n < 4; ++n) {
        auto bytes = encodeJpeg(slice(n, 32, 24), 100);
        ASSERT_TRUE(bytes.ok());
        std::ofstream(dir / ("scan_" + std::to_string(n) + ".JPG"), std::ios::binary) << *bytes;
    }
    ImageSetOptions options;
    options.spacingMm = {0.5, 0.5, 2.0};
    options.spacingGiven = true;
    auto read = readImageSet(dir / "scan_2.JPG", options);
    ASSERT_TRUE(read.ok()) << read.error().message;
    EXPECT_EQ(read->volume.dimensions(), glm::ivec3(32, 24, 4));
    EXPECT_EQ(read->volume.spacingMm(), glm::dvec3(0.5, 0.5, 2.0));
    // Quality 100 is nearly lossless on a smooth pattern.
    double worst = 0;
    for (int n = 0; n < 4; ++n) {
        const Image expected = slice(n, 32, 24);
        for (int y = 2; y < 22; ++y)
            for (int x = 2; x < 30; ++x)
                worst = std::max(worst, std::abs(read->volume.at(x, y, n) - static_cast<double>(expected.row(y)[x])));
    }
    EXPECT_LE(worst, 8.0);
}

TEST(ImageSetTest, BadSetsAreRefusedNamingTheFile) {
    TempDir dir;
    writePngSet(dir.path(), "img_", 0, 5, 3);
    ASSERT_TRUE(writePng(dir / "img_006.png", slice(6, 21, 16)).ok());
    auto mixed = readImageSet(dir / "img_000.png");
    ASSERT_FALSE(mixed.ok());
    EXPECT_TRUE(mentions(mixed.error().message, "img_006.png")) << mixed.error().message;
    EXPECT_TRUE(mentions(mixed.error().message, "one size"));

    fs::remove(dir / "img_006.png");
    std::ofstream(dir / "img_003.png", std::ios::trunc) << "not a png";
    auto damaged = readImageSet(dir / "img_000.png");
    ASSERT_FALSE(damaged.ok());
    EXPECT_TRUE(mentions(damaged.error().message, "img_003.png")) << damaged.error().message;

    auto unnumbered = readImageSet(dir / "cover.png");
    ASSERT_FALSE(unnumbered.ok());
    EXPECT_TRUE(mentions(unnumbered.error().message, "no number")) << unnumbered.error().message;
    auto missing = readImageSet(dir / "img_050.png");
    ASSERT_FALSE(missing.ok());
    EXPECT_TRUE(mentions(missing.error().message, "does not exist"));
}

}  // namespace
}  // namespace volfocus::io
