#include "core/CommandLine.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace volfocus {
namespace {

enum class Mapping { None, Bifocal, Fisheye, Lens };
constexpr Choice<Mapping> kMappings[] = {
    {"none", Mapping::None}, {"bifocal", Mapping::Bifocal}, {"fisheye", Mapping::Fisheye}, {"lens", Mapping::Lens}};
constexpr Choice<bool> kOnOff[] = {{"on", true}, {"off", false}};

// A program with one option of every kind, as the mains read theirs.
struct Options {
    std::string out;
    double step = 0.5;
    long long frames = 5;
    PixelSize size{640, 480};
    Mapping mapping = Mapping::None;
    bool shading = true;
    bool help = false;
    std::vector<double> point{0, 0, 0};
    std::vector<std::string> positional;
};

Options read(CommandLine& line) {
    Options o;
    while (line.next()) {
        if (line.is("--out")) o.out = line.value();
        else if (line.is("--step")) o.step = line.number();
        else if (line.is("--frames")) o.frames = line.integer(1);
        else if (line.is("--seed")) line.integer(0);
        else if (line.is("--level")) line.integer(1, 8);
        else if (line.is("--size")) o.size = line.size({2, 2}, {8192, 8192});
        else if (line.is("--locate")) o.point = line.numbers(3, "X,Y,Z");
        else if (line.is("--mapping")) o.mapping = line.choice(kMappings);
        else if (line.is("--shading")) o.shading = line.choice(kOnOff);
        else if (line.isHelp()) o.help = true;
        else if (!line.isOption()) o.positional.push_back(line.current());
        else line.unknown();
    }
    return o;
}

TEST(CommandLineTest, AWrongCommandLineIsOneSentenceNamingTheOptionAndTheText) {
    struct Row {
        const char* what;
        std::vector<std::string> arguments;
        std::string sentence;
    };
    const std::vector<Row> rows = {
        {"a value missing at the end", {"--out"}, "--out needs a value."},
        {"a number missing at the end", {"--size"}, "--size needs a value."},
        {"not a number", {"--step", "fast"}, "--step needs a number, not \"fast\"."},
        {"a number with a unit", {"--step", "0.5mm"}, "--step needs a number, not \"0.5mm\"."},
        {"no number is infinite", {"--step", "inf"}, "--step needs a number, not \"inf\"."},
        {"not whole", {"--frames", "2.5"}, "--frames needs a positive whole number, not \"2.5\"."},
        {"below a positive count", {"--frames", "0"}, "--frames needs a positive whole number, not \"0\"."},
        {"below another least", {"--seed", "-1"}, "--seed needs a whole number of at least 0, not \"-1\"."},
        {"outside a range", {"--level", "9"}, "--level needs a whole number from 1 to 8, not \"9\"."},
        {"a size without its x", {"--size", "10"}, "--size takes WxH from 2x2 to 8192x8192, not \"10\"."},
        {"a size too small", {"--size", "1x480"}, "--size takes WxH from 2x2 to 8192x8192, not \"1x480\"."},
        {"a size too large", {"--size", "640x9000"}, "--size takes WxH from 2x2 to 8192x8192, not \"640x9000\"."},
        {"a size with a fraction",
         {"--size", "640.5x480"},
         "--size takes WxH from 2x2 to 8192x8192, not \"640.5x480\"."},
        {"two of three numbers", {"--locate", "1,2"}, "--locate needs 3 numbers as X,Y,Z, not \"1,2\"."},
        {"four of three numbers", {"--locate", "1,2,3,4"}, "--locate needs 3 numbers as X,Y,Z, not \"1,2,3,4\"."},
        {"an empty number", {"--locate", "1,,3"}, "--locate needs 3 numbers as X,Y,Z, not \"1,,3\"."},
        {"a word not among four", {"--mapping", "warp"}, "--mapping is none, bifocal, fisheye or lens, not \"warp\"."},
        {"a word not among two", {"--shading", "yes"}, "--shading is on or off, not \"yes\"."},
        {"an unknown option", {"--bogus"}, "unknown option \"--bogus\"."},
        {"an unknown short option", {"-x"}, "unknown option \"-x\"."},
        {"the first mistake is the one told", {"--bogus", "--step", "fast"}, "unknown option \"--bogus\"."},
    };
    for (const Row& row : rows) {
        SCOPED_TRACE(row.what);
        CommandLine line(row.arguments);
        read(line);
        ASSERT_FALSE(line.ok());
        EXPECT_EQ(line.error().message, row.sentence);
    }
}

TEST(CommandLineTest, ReadsOptionsTheirValuesAndPositionalsInOrder) {
    CommandLine line({"SRC", "--out", "a.png", "--step", "0.25", "--frames", "3", "--size", "96x64", "--mapping",
                      "lens", "--shading", "off", "--locate", "-12.5,3,1e2", "-", "DEST"});
    const Options o = read(line);
    ASSERT_TRUE(line.ok()) << line.error().message;
    EXPECT_EQ(o.out, "a.png");
    EXPECT_EQ(o.step, 0.25);
    EXPECT_EQ(o.frames, 3);
    EXPECT_EQ(o.size.width, 96);
    EXPECT_EQ(o.size.height, 64);
    EXPECT_EQ(o.mapping, Mapping::Lens);
    EXPECT_FALSE(o.shading);
    EXPECT_EQ(o.point, (std::vector<double>{-12.5, 3.0, 100.0}));
    EXPECT_EQ(o.positional, (std::vector<std::string>{"SRC", "-", "DEST"})) << "\"-\" is a positional (stdin)";
}

TEST(CommandLineTest, AValueMayLookLikeAnOption) {
    CommandLine line({"--out", "--help"});
    const Options o = read(line);
    ASSERT_TRUE(line.ok()) << line.error().message;
    EXPECT_EQ(o.out, "--help");
    EXPECT_FALSE(o.help);
}

TEST(CommandLineTest, HelpIsLongOrShort) {
    for (const char* help : {"--help", "-h"}) {
        CommandLine line({help});
        EXPECT_TRUE(read(line).help) << help;
        EXPECT_TRUE(line.ok());
    }
}

TEST(CommandLineTest, ProgramsCheckTheirOwnRulesWithTheSameSentences) {
    CommandLine line(std::vector<std::string>{"--out"});
    ASSERT_TRUE(line.next());
    line.reject("--out FILE.png is required.");
    line.reject("a later mistake");
    EXPECT_FALSE(line.next()) << "a mistake ends the reading";
    EXPECT_EQ(line.error().message, "--out FILE.png is required.");
}

TEST(CommandLineTest, AUsageErrorNamesTheProgramThenShowsTheUsageAndIsExitCode64) {
    testing::internal::CaptureStderr();
    const int code = usageError("volfocus-render", "unknown option \"--bogus\".", "usage: volfocus-render ...\n");
    EXPECT_EQ(testing::internal::GetCapturedStderr(),
              "volfocus-render: unknown option \"--bogus\".\nusage: volfocus-render ...\n");
    EXPECT_EQ(code, 64) << "sysexits.h EX_USAGE";
}

TEST(CommandLineTest, ReadsArgvWithoutTheProgramName) {
    const char* argv[] = {"volfocus-render", "--step", "2"};
    CommandLine line(3, argv);
    EXPECT_EQ(read(line).step, 2.0);
    EXPECT_TRUE(line.ok());
}

}  // namespace
}  // namespace volfocus
