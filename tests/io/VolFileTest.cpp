#include "io/VolFile.h"

#include "TempDir.h"
#include "core/AtomicFile.h"
#include "core/CtaPhantom.h"

#include <gtest/gtest.h>

#include <fstream>

namespace volfocus::io {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

bool mentions(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

Volume phantom() {
    auto p = makeCtaPhantom(ctaPhantomParams(CtaPhantomSize::Tiny));
    EXPECT_TRUE(p.ok());
    return std::move(p->volume);
}

TEST(VolFileTest, SixteenBitRoundTripsInBothByteOrders) {
    TempDir dir;
    const Volume v = phantom();
    for (const bool big : {false, true}) {
        SCOPED_TRACE(big ? "big endian" : "little endian");
        const fs::path header = dir / (big ? "be.vol" : "le.vol");
        ASSERT_TRUE(writeVolFile(header, v, {2, big}).ok());
        EXPECT_EQ(readFile(header, 4096).value(),
                  std::string("\\raw 0 64 64 48 1 2 ") + (big ? "1" : "0") + "\n" + (big ? "be.raw" : "le.raw") + "\n");
        VolReadOptions options;
        options.spacingMm = v.spacingMm();
        options.spacingGiven = true;
        auto read = readVolFile(header, options);
        ASSERT_TRUE(read.ok()) << read.error().message;
        EXPECT_TRUE(std::ranges::equal(read->volume.voxels(), v.voxels()));
        EXPECT_EQ(read->volume.spacingMm(), v.spacingMm());
        EXPECT_TRUE(std::any_of(read->warnings.begin(), read->warnings.end(),
                                [](const std::string& w) { return mentions(w, "orientation"); }));
    }
    // The byte order really differs on disk.
    EXPECT_NE(readFile(dir / "le.raw", 1 << 20).value(), readFile(dir / "be.raw", 1 << 20).value());
}

TEST(VolFileTest, EightBitExportMapsTheValueRangeOntoBytes) {
    TempDir dir;
    const Volume v = phantom();
    ASSERT_TRUE(writeVolFile(dir / "v8.vol", v, {1, false}).ok());
    auto read = readVolFile(dir / "v8.vol");
    ASSERT_TRUE(read.ok()) << read.error().message;
    EXPECT_EQ(read->volume.huRange().min, 0);
    EXPECT_EQ(read->volume.huRange().max, 255);
    const double lo = v.huRange().min;
    const double span = v.huRange().max - lo;
    for (std::size_t i = 0; i < v.voxels().size(); i += 97) {
        EXPECT_NEAR(read->volume.voxels()[i], (v.voxels()[i] - lo) / span * 255.0, 0.5 + 1e-9);
    }
    EXPECT_TRUE(std::any_of(read->warnings.begin(), read->warnings.end(),
                            [](const std::string& w) { return mentions(w, "1 mm was assumed"); }));
}

// A header as the thesis' OSCVR tools wrote it: a 16-byte raw header,
// big-endian unsigned 16-bit voxels.
TEST(VolFileTest, ReadsAHeaderSizeAndUnsignedBigEndianData) {
    TempDir dir;
    std::string raw(16, 'h');
    for (const unsigned v : {1u, 256u, 40000u, 7u, 65535u, 0u}) {
        raw += static_cast<char>(v >> 8);
        raw += static_cast<char>(v & 0xFF);
    }
    std::ofstream(dir / "data.bin", std::ios::binary) << raw;
    std::ofstream(dir / "old.vol") << "\\raw 16 3 2 1 1 2 1\r\ndata.bin\r\n";
    VolReadOptions options;
    options.signed16 = false;
    auto read = readVolFile(dir / "old.vol", options);
    ASSERT_TRUE(read.ok()) << read.error().message;
    EXPECT_EQ(read->volume.dimensions(), glm::ivec3(3, 2, 1));
    EXPECT_EQ(std::vector<int16_t>(read->volume.voxels().begin(), read->volume.voxels().end()),
              (std::vector<int16_t>{1, 256, 32767, 7, 32767, 0}));
    EXPECT_TRUE(std::any_of(read->warnings.begin(), read->warnings.end(),
                            [](const std::string& w) { return mentions(w, "2 voxels above 32767"); }));
}

TEST(VolFileTest, BadHeadersAreRefusedWithTheReason) {
    struct Row {
        const char* header;
        const char* mentions;
    };
    const Row rows[] = {
        {"P5 3 2 255\n", "not a .vol header"},
        {"\\raw 0 4 4\ndata.raw\n", "not a .vol header"},
        {"\\raw 0 2 2 2 1 2 0\n", "names no raw data file"},
        {"\\raw 0 2 2 2 3 1 0\ndata.raw\n", "3 channels"},
        {"\\raw 0 2 2 2 1 4 0\ndata.raw\n", "channel size of 4"},
        {"\\raw 0 2 2 2 1 2 5\ndata.raw\n", "endianness 5"},
        {"\\raw 0 0 2 2 1 2 0\ndata.raw\n", "0 x 2 x 2"},
        {"\\raw 0 8000 8000 8000 1 2 0\ndata.raw\n", "import limit"},
        {"\\raw 0 4 4 4 1 2 0\ndata.raw\n", "needs 128"},
        {"\\raw 0 2 2 2 1 2 0\nmissing.raw\n", "missing.raw"},
    };
    for (const Row& row : rows) {
        SCOPED_TRACE(row.header);
        TempDir dir;
        std::ofstream(dir / "data.raw", std::ios::binary) << std::string(16, '\0');
        std::ofstream(dir / "bad.vol") << row.header;
        auto read = readVolFile(dir / "bad.vol");
        ASSERT_FALSE(read.ok());
        EXPECT_TRUE(mentions(read.error().message, row.mentions)) << read.error().message;
    }
}

}  // namespace
}  // namespace volfocus::io
