// Imports on every core (issue 28): the volume, its warnings and its body
// mask are the same, byte for byte, on one thread and on several, for every
// path the work is split on: files decoded side by side (uncompressed,
// JPEG 2000, RLE, JPEG), the frames of one multi-frame JPEG 2000 file,
// the resampling of a tilted stack and the body mask's per-slice steps. A
// damaged file gives the same error as on one thread: the first in the
// order one thread reads the files.
#include "DicomTestSupport.h"
#include "Jpeg2000TestSupport.h"
#include "core/BodyMask.h"
#include "io/DicomImport.h"
#include "io/DicomScan.h"

#include <gtest/gtest.h>

#include <cstring>
#include <functional>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace volfocus;
namespace vt = volfocus::testing;
using vt::TempDir;

namespace {

Result<io::ImportedCase> importWith(const fs::path& source, int threads) {
    auto scan = io::scanDicom(source);
    if (!scan) return scan.error();
    std::vector<std::string> notes;
    auto series = io::chooseSeries(*scan, std::nullopt, notes);
    if (!series) return series.error();
    io::ImportLimits limits;
    limits.threads = threads;
    return io::importDicomSeries(*series.value(), limits);
}

// A CT series of 12 slices of 200 x 180 (0.5 mm pixels) with values that
// differ in every voxel: a body (a disc of tissue 70 mm across, thicker
// than the mask's erosion takes away) in air, for the mask to find.
vt::StoredSeries ctSeries(bool multiFrame) {
    vt::StoredSeries s;
    s.columns = 200;
    s.rows = 180;
    s.slices = 12;
    s.multiFrame = multiFrame;
    s.value = [](int k, int i, int j) {
        const int di = i - 100;
        const int dj = j - 90;
        return di * di + dj * dj < 70 * 70 ? 40 + (i * 7 + j * 3 + k * 11) % 200 : -1000 + (i + j + k) % 5;
    };
    return s;
}

bool noneDamaged(int) { return false; }

vt::Encapsulation jpeg2000Of(const vt::StoredSeries& series, std::function<bool(int slice)> damaged = noneDamaged) {
    vt::Encapsulation how;
    how.frame = [series, damaged](int k) {
        std::vector<std::uint8_t> bytes = vt::encodeJ2k(series.samples(k));
        if (damaged(k)) bytes.resize(bytes.size() / 3);
        return bytes;
    };
    return how;
}

struct ParallelCase {
    const char* name;
    // Writes the series into the folder (or names one) and returns its path.
    std::function<fs::path(const fs::path& scratch)> source;
};

void PrintTo(const ParallelCase& c, std::ostream* out) { *out << c.name; }

const ParallelCase kCases[] = {
    {"phantomTiltResampled", [](const fs::path&) { return vt::dicomData("phantom-tilt"); }},
    {"uncompressedSlices",
     [](const fs::path& dir) {
         vt::writeStoredSeries(dir / "plain", ctSeries(false), std::nullopt);
         return dir / "plain";
     }},
    {"jpeg2000Slices",
     [](const fs::path& dir) {
         const auto series = ctSeries(false);
         vt::writeStoredSeries(dir / "j2k", series, jpeg2000Of(series));
         return dir / "j2k";
     }},
    {"jpeg2000MultiFrame",
     [](const fs::path& dir) {
         const auto series = ctSeries(true);
         vt::writeStoredSeries(dir / "mf", series, jpeg2000Of(series));
         return dir / "mf";
     }},
    {"rle", [](const fs::path&) { return vt::dicomData("ts/4.dcm"); }},
    {"jpegLossless", [](const fs::path&) { return vt::dicomData("ts/5.dcm"); }},
};

class ParallelImportTest : public ::testing::TestWithParam<ParallelCase> {};

TEST_P(ParallelImportTest, TheVolumeAndItsMaskAreTheSameOnOneThreadAndOnSeveral) {
    TempDir scratch;
    const fs::path source = GetParam().source(scratch.path());
    auto one = importWith(source, 1);
    ASSERT_TRUE(one) << one.error().message;
    const auto oneVoxels = one->volume.voxels();
    BodyMaskParams oneThread;
    oneThread.threads = 1;
    auto oneMask = computeBodyMask(one->volume, oneThread);
    ASSERT_TRUE(oneMask) << oneMask.error().message;
    for (const int threads : {2, 3, 8}) {
        auto many = importWith(source, threads);
        ASSERT_TRUE(many) << threads << " threads: " << many.error().message;
        const auto voxels = many->volume.voxels();
        ASSERT_EQ(voxels.size(), oneVoxels.size()) << threads;
        EXPECT_EQ(std::memcmp(voxels.data(), oneVoxels.data(), voxels.size() * sizeof voxels[0]), 0) << threads;
        EXPECT_EQ(many->info.warnings, one->info.warnings) << threads;
        EXPECT_EQ(many->info.resampled, one->info.resampled) << threads;
        BodyMaskParams params;
        params.threads = threads;
        auto mask = computeBodyMask(many->volume, params);
        ASSERT_TRUE(mask) << mask.error().message;
        EXPECT_EQ(mask->inside, oneMask->inside) << threads;
        EXPECT_EQ(mask->outsideVoxels, oneMask->outsideVoxels) << threads;
        EXPECT_EQ(mask->bodyFound, oneMask->bodyFound) << threads;
        EXPECT_EQ(mask->boundsMin, oneMask->boundsMin) << threads;
        EXPECT_EQ(mask->boundsMax, oneMask->boundsMax) << threads;
    }
}

INSTANTIATE_TEST_SUITE_P(Sources, ParallelImportTest, ::testing::ValuesIn(kCases),
                         [](const auto& c) { return std::string(c.param.name); });

// The phantom's tilt is resampled, and the disc series has a body: the
// cases above are no trivial ones.
TEST(ParallelImportSourcesTest, TheCasesResampleAndFindABody) {
    auto tilt = importWith(vt::dicomData("phantom-tilt"), 1);
    ASSERT_TRUE(tilt) << tilt.error().message;
    EXPECT_TRUE(tilt->info.resampled);
    TempDir scratch;
    vt::writeStoredSeries(scratch.path() / "plain", ctSeries(false), std::nullopt);
    auto disc = importWith(scratch.path() / "plain", 1);
    ASSERT_TRUE(disc) << disc.error().message;
    auto mask = computeBodyMask(disc->volume);
    ASSERT_TRUE(mask) << mask.error().message;
    EXPECT_TRUE(mask->bodyFound);
    EXPECT_GT(mask->outsideVoxels, 0);
}

// Frames 4 and 9 truncated: whichever thread meets which first, the error
// is frame 4's file, as on one thread.
struct DamagedCase {
    const char* name;
    bool multiFrame;
};

void PrintTo(const DamagedCase& c, std::ostream* out) { *out << c.name; }

class ParallelDamagedImportTest : public ::testing::TestWithParam<DamagedCase> {};

TEST_P(ParallelDamagedImportTest, TheErrorIsTheOneOneThreadFindsFirst) {
    TempDir scratch;
    const auto series = ctSeries(GetParam().multiFrame);
    vt::writeStoredSeries(scratch.path() / "bad", series, jpeg2000Of(series, [](int k) { return k == 4 || k == 9; }));
    auto one = importWith(scratch.path() / "bad", 1);
    ASSERT_FALSE(one);
    for (const int threads : {2, 8}) {
        auto many = importWith(scratch.path() / "bad", threads);
        ASSERT_FALSE(many) << threads;
        EXPECT_EQ(many.error().message, one.error().message) << threads;
    }
}

INSTANTIATE_TEST_SUITE_P(Damaged, ParallelDamagedImportTest,
                         ::testing::Values(DamagedCase{"slices", false}, DamagedCase{"multiFrame", true}),
                         [](const auto& c) { return std::string(c.param.name); });

}  // namespace
