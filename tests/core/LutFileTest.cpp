#include "core/LutFile.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace volfocus {
namespace {

namespace fs = std::filesystem;

TEST(LutFileTest, ParsesTheThesisFormat) {
    const auto lut = parseLut("3\n0 0 0 0\n128 128 128 64\r\n255 255 255 255\n\n", "ramp.lut");
    ASSERT_TRUE(lut.ok()) << lut.error().message;
    ASSERT_EQ(lut->size(), 3u);
    EXPECT_FLOAT_EQ((*lut)[1].r, 128 / 255.0f);
    EXPECT_FLOAT_EQ((*lut)[1].a, 64 / 255.0f);
}

TEST(LutFileTest, WriteThenReadGivesTheSameEntries) {
    const fs::path dir = fs::temp_directory_path() / ("volfocus-lut-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    std::vector<glm::vec4> entries;
    for (int i = 0; i < 256; ++i) {
        const float v = static_cast<float>(i) / 255.0f;
        entries.emplace_back(v, v, 1.0f - v, v * v);
    }
    const fs::path file = dir / "map.lut";
    ASSERT_TRUE(writeLutFile(file, entries).ok());
    const auto back = readLutFile(file);
    ASSERT_TRUE(back.ok()) << back.error().message;
    ASSERT_EQ(back->size(), entries.size());
    for (std::size_t i = 0; i < entries.size(); ++i) {
        for (int c = 0; c < 4; ++c) EXPECT_NEAR((*back)[i][c], entries[i][c], 0.5f / 255.0f);
    }
    int files = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
    EXPECT_EQ(files, 1) << "no temporary file left behind";
    fs::remove_all(dir);
}

struct BadLut {
    const char* name;
    const char* text;
    const char* message;
};

class LutFileRejectsTest : public ::testing::TestWithParam<BadLut> {};

TEST_P(LutFileRejectsTest, WithTheFileLineAndProblem) {
    const auto lut = parseLut(GetParam().text, "bad.lut");
    ASSERT_FALSE(lut.ok());
    EXPECT_EQ(lut.error().message, GetParam().message);
}

INSTANTIATE_TEST_SUITE_P(
    BadFiles, LutFileRejectsTest,
    ::testing::Values(
        BadLut{"Empty", "", "'bad.lut' is empty; a colour map starts with its number of entries."},
        BadLut{"CountNotANumber", "many\n", "'bad.lut' line 1: expected the number of entries, found 'many'."},
        BadLut{"CountZero", "0\n", "'bad.lut' line 1: a colour map has 1 to 65536 entries, not 0."},
        BadLut{"CountHuge", "99999999999\n", "'bad.lut' line 1: a colour map has 1 to 65536 entries, not 99999999999."},
        BadLut{"TooFewEntries", "3\n1 2 3 4\n", "'bad.lut' declares 3 entries but has 1."},
        BadLut{"TooManyEntries", "1\n1 2 3 4\n5 6 7 8\n",
               "'bad.lut' line 3: the file declares 1 entries but has more."},
        BadLut{"ThreeComponents", "1\n1 2 3\n",
               "'bad.lut' line 2: an entry has 4 components (R G B A), this line has 3."},
        BadLut{"FractionalComponent", "1\n1 2 0.5 4\n",
               "'bad.lut' line 2: the blue component '0.5' is not a whole number."},
        BadLut{"OutOfRange", "1\n1 2 3 300\n", "'bad.lut' line 2: the alpha component is 300; it must be 0 to 255."},
        BadLut{"Negative", "1\n-1 2 3 4\n", "'bad.lut' line 2: the red component is -1; it must be 0 to 255."}),
    [](const auto& p) { return std::string(p.param.name); });

TEST(LutFileTest, MissingFileIsNamed) {
    const auto lut = readLutFile("/nonexistent/volfocus/map.lut");
    ASSERT_FALSE(lut.ok());
    EXPECT_NE(lut.error().message.find("'/nonexistent/volfocus/map.lut'"), std::string::npos);
}

TEST(LutFileTest, RefusesToWriteAnEmptyMap) {
    EXPECT_FALSE(writeLutFile(fs::temp_directory_path() / "empty.lut", {}).ok());
}

}  // namespace
}  // namespace volfocus
