#include "io/PngImage.h"

#include "TempDir.h"
#include "core/AtomicFile.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <fstream>

namespace volfocus::io {
namespace {

using testing::TempDir;

Image pattern(int width, int height, int channels) {
    Image image = Image::blank(width, height, channels);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            for (int c = 0; c < channels; ++c)
                image.row(y)[x * channels + c] = static_cast<std::uint8_t>((x * 7 + y * 13 + c * 61) & 0xFF);
    return image;
}

void writeBytes(const std::filesystem::path& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary) << bytes;
}

std::uint32_t crc32(const std::string& data) {
    std::uint32_t crc = 0xFFFFFFFFu;
    for (unsigned char byte : data) {
        crc ^= byte;
        for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
    return ~crc;
}

std::string bigEndian(std::uint32_t v) {
    return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8), static_cast<char>(v)};
}

TEST(PngImageTest, RoundTripsGreyGreyAlphaRgbAndRgbaExactly) {
    TempDir dir;
    for (int channels = 1; channels <= 4; ++channels) {
        SCOPED_TRACE(channels);
        const Image original = pattern(37, 23, channels);
        const auto path = dir / ("image" + std::to_string(channels) + ".png");
        ASSERT_TRUE(writePng(path, original).ok());
        auto read = readPng(path);
        ASSERT_TRUE(read.ok()) << read.error().message;
        EXPECT_EQ(read->width, 37);
        EXPECT_EQ(read->height, 23);
        EXPECT_EQ(read->channels, channels);
        EXPECT_EQ(read->pixels, original.pixels);
    }
}

TEST(PngImageTest, ConvertsBetweenLayoutsOnRead) {
    TempDir dir;
    Image grey = Image::blank(2, 1, 1);
    grey.pixels = {10, 200};
    ASSERT_TRUE(writePng(dir / "grey.png", grey).ok());
    auto rgba = readPng(dir / "grey.png", 4);
    ASSERT_TRUE(rgba.ok()) << rgba.error().message;
    EXPECT_EQ(rgba->pixels, (std::vector<std::uint8_t>{10, 10, 10, 255, 200, 200, 200, 255}));

    Image rgb = Image::blank(1, 1, 3);
    rgb.pixels = {255, 0, 0};
    ASSERT_TRUE(writePng(dir / "red.png", rgb).ok());
    auto asGrey = readPng(dir / "red.png", 1);
    ASSERT_TRUE(asGrey.ok());
    // libpng takes the luminance in linear light (0.2126 for red) and
    // encodes it back to sRGB: 0.2126 ^ (1 / 2.4) ... = 127 of 255.
    EXPECT_NEAR(asGrey->pixels[0], 127, 2);
}

TEST(PngImageTest, OverwritesAtomicallyAndLeavesNoTemporaryFiles) {
    TempDir dir;
    const auto path = dir / "out.png";
    ASSERT_TRUE(writePng(path, pattern(8, 8, 3)).ok());
    ASSERT_TRUE(writePng(path, pattern(4, 4, 1)).ok());
    auto read = readPng(path);
    ASSERT_TRUE(read.ok());
    EXPECT_EQ(read->width, 4);
    int files = 0;
    for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir.path())) ++files;
    EXPECT_EQ(files, 1);
}

TEST(PngImageTest, AnInvalidImageIsRefusedAndTheOldFileKept) {
    TempDir dir;
    const auto path = dir / "keep.png";
    ASSERT_TRUE(writePng(path, pattern(3, 3, 1)).ok());
    Image broken = pattern(3, 3, 1);
    broken.pixels.pop_back();
    auto written = writePng(path, broken);
    ASSERT_FALSE(written.ok());
    EXPECT_NE(written.error().message.find("needs 9 bytes but holds 8"), std::string::npos) << written.error().message;
    EXPECT_TRUE(readPng(path).ok());

    auto unwritable = writePng(dir / "missing-folder" / "x.png", pattern(2, 2, 1));
    ASSERT_FALSE(unwritable.ok());
    EXPECT_NE(unwritable.error().message.find("missing-folder"), std::string::npos);
}

TEST(PngImageTest, BadFilesGiveAClearMessageNamingTheFile) {
    TempDir dir;
    auto good = encodePng(pattern(16, 16, 3));
    ASSERT_TRUE(good.ok());
    // An IHDR chunk declaring 100000 x 100000 pixels, with a correct CRC.
    std::string ihdr = "IHDR" + bigEndian(100000) + bigEndian(100000) + std::string("\x08\x02\x00\x00\x00", 5);
    // The header is read up to the first image data chunk.
    const std::string idat = std::string("IDAT\x78\x9c\x03\x00", 8);
    const std::string huge = std::string("\x89PNG\r\n\x1a\n", 8) + bigEndian(13) + ihdr + bigEndian(crc32(ihdr)) +
                             bigEndian(4) + idat + bigEndian(crc32(idat));
    struct Row {
        const char* name;
        std::string bytes;
        const char* mentions;
    };
    const Row rows[] = {
        {"empty.png", "", "not a PNG image"},
        {"text.png", "this is not an image at all", "not a PNG image"},
        {"truncated.png", good->substr(0, good->size() / 2), "damaged PNG"},
        {"huge.png", huge, "100000 x 100000"},
    };
    for (const Row& row : rows) {
        SCOPED_TRACE(row.name);
        const auto path = dir / row.name;
        writeBytes(path, row.bytes);
        auto read = readPng(path);
        ASSERT_FALSE(read.ok());
        EXPECT_NE(read.error().message.find(row.name), std::string::npos) << read.error().message;
        EXPECT_NE(read.error().message.find(row.mentions), std::string::npos) << read.error().message;
    }
    auto missing = readPng(dir / "nowhere.png");
    ASSERT_FALSE(missing.ok());
    EXPECT_NE(missing.error().message.find("nowhere.png"), std::string::npos);
}

}  // namespace
}  // namespace volfocus::io
