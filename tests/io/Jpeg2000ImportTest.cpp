// JPEG 2000 and HTJ2K import (io/Jpeg2000Frame.h, io/EncapsulatedFrames.h):
// series encoded here with the real OpenJPEG (and ojph_compress for HTJ2K)
// must import to exactly the voxels of the same series written
// uncompressed; damaged or inconsistent codestreams must be refused with a
// sentence naming the file.

#include "DicomTestSupport.h"
#include "Jpeg2000TestSupport.h"
#include "io/DicomImport.h"
#include "io/DicomScan.h"
#include "io/Jpeg2000Frame.h"

#include <algorithm>
#include <random>

namespace volfocus::io {
namespace {

namespace fs = std::filesystem;
using testing::dicomData;
using testing::Encapsulation;
using testing::importFolder;
using testing::StoredSeries;
using testing::TempDir;

bool mentions(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// Noise over the whole range Bits Stored allows, its two extremes at the
// first two pixels of the first slice so that both are always exercised.
std::function<int(int, int, int)> noiseIn(int bitsStored, bool isSigned) {
    const int low = isSigned ? -(1 << (bitsStored - 1)) : 0;
    const int high = isSigned ? (1 << (bitsStored - 1)) - 1 : (1 << bitsStored) - 1;
    return [=](int k, int i, int j) {
        if (k == 0 && j == 0 && i < 2) return i == 0 ? low : high;
        std::uint32_t h = static_cast<std::uint32_t>(k * 7919 + j * 104729 + i * 15485863) * 2654435761u;
        h ^= h >> 15;
        return low + static_cast<int>(h % static_cast<std::uint32_t>(high - low + 1));
    };
}

// Imports `series` uncompressed and encapsulated as `how` says; the two
// volumes must agree voxel for voxel. Returns the encapsulated import.
std::optional<ImportedCase> expectSameAsUncompressed(const StoredSeries& series, Encapsulation how) {
    TempDir dir;
    testing::writeStoredSeries(dir / "plain", series, std::nullopt);
    if (!how.frame) how.frame = [&](int k) { return testing::encodeJ2k(series.samples(k)); };
    testing::writeStoredSeries(dir / "j2k", series, how);
    auto plain = importFolder(dir / "plain");
    auto coded = importFolder(dir / "j2k");
    EXPECT_TRUE(plain.ok()) << plain.error().message;
    EXPECT_TRUE(coded.ok()) << coded.error().message;
    if (!plain || !coded) return std::nullopt;
    EXPECT_EQ(coded->volume.dimensions(), glm::ivec3(series.columns, series.rows, series.slices));
    EXPECT_EQ(coded->volume.geometry().voxelToLps, plain->volume.geometry().voxelToLps);
    const auto a = plain->volume.voxels();
    const auto b = coded->volume.voxels();
    EXPECT_EQ(a.size(), b.size());
    for (std::size_t p = 0; p < std::min(a.size(), b.size()); ++p) {
        if (a[p] != b[p]) {
            ADD_FAILURE() << "voxel " << p << " is " << b[p] << ", uncompressed " << a[p];
            break;
        }
    }
    // The extremes survive: neither import clipped or masked them away.
    const int expectLow = series.isSigned ? -(1 << (series.bitsStored - 1)) : 0;
    EXPECT_EQ(*std::min_element(b.begin(), b.end()), expectLow);
    return std::move(coded).value();
}

TEST(Jpeg2000ImportTest, LosslessSeriesImportToTheVoxelsOfTheUncompressedSeries) {
    struct Row {
        const char* what;
        int bitsAllocated;
        int bitsStored;
        bool isSigned;
        bool multiFrame;
        unsigned fragmentKb;
        bool offsetTable;
    };
    const Row rows[] = {
        {"8-bit unsigned, a file per slice", 8, 8, false, false, 0, true},
        {"8-bit signed, multi-frame with an offset table", 8, 8, true, true, 0, true},
        {"16-bit unsigned, a file per slice, 1 KiB fragments", 16, 16, false, false, 1, false},
        {"16-bit signed, multi-frame, 1 KiB fragments and an offset table", 16, 16, true, true, 1, true},
        {"16-bit signed, multi-frame, 1 KiB fragments, no offset table", 16, 16, true, true, 1, false},
        {"12 of 16 bits signed, multi-frame, a fragment per frame, no offset table", 16, 12, true, true, 0, false},
        {"12 of 16 bits unsigned, a file per slice", 16, 12, false, false, 0, true},
    };
    for (const Row& row : rows) {
        SCOPED_TRACE(row.what);
        StoredSeries series;
        series.bitsAllocated = row.bitsAllocated;
        series.bitsStored = row.bitsStored;
        series.isSigned = row.isSigned;
        series.multiFrame = row.multiFrame;
        series.value = noiseIn(row.bitsStored, row.isSigned);
        Encapsulation how;
        how.fragmentKb = row.fragmentKb;
        how.offsetTable = row.offsetTable;
        const auto imported = expectSameAsUncompressed(series, how);
        ASSERT_TRUE(imported);
        for (const std::string& warning : imported->info.warnings) EXPECT_FALSE(mentions(warning, "lossy")) << warning;
    }
}

// Some writers wrap the codestream in JP2 boxes (ISO/IEC 15444-1 Annex I).
TEST(Jpeg2000ImportTest, AFrameWrappedInJp2BoxesDecodesLikeTheBareCodestream) {
    StoredSeries series;
    series.slices = 2;
    series.value = noiseIn(16, true);
    Encapsulation how;
    how.frame = [&](int k) { return testing::encodeJ2k(series.samples(k), OPJ_CODEC_JP2); };
    expectSameAsUncompressed(series, how);
}

// Tiles (ISO/IEC 15444-1 B.3) of a sensible size decode like one tile:
// 40 x 32 pixels in tiles of 16 x 16 (3 x 2 tiles, the last ones partial).
TEST(Jpeg2000ImportTest, ATiledFrameDecodesLikeAnUntiledOne) {
    StoredSeries series;
    series.slices = 2;
    series.isSigned = false;
    series.value = noiseIn(16, false);
    Encapsulation how;
    how.frame = [&](int k) {
        testing::J2kSamples tiled = series.samples(k);
        tiled.tileSide = 16;
        return testing::encodeJ2k(tiled);
    };
    expectSameAsUncompressed(series, how);
}

// ../shared/data/dicom/phantom-tilt, every slice re-encoded losslessly with
// OpenJPEG: the case volfocus-import writes has the original's checksum.
TEST(Jpeg2000ImportTest, ThePhantomReencodedAsJpeg2000ImportsToTheSameVolumeChecksum) {
    TempDir dir;
    const fs::path coded = dir / "phantom-j2k";
    fs::create_directories(coded);
    int slices = 0;
    for (const auto& entry : fs::directory_iterator(dicomData("phantom-tilt"))) {
        DcmFileFormat file;
        if (file.loadFile(entry.path().string().c_str()).bad()) continue;
        DcmDataset& ds = *file.getDataset();
        const Uint16* words = nullptr;
        Uint16 rows = 0, columns = 0, bitsStored = 0, representation = 0;
        if (ds.findAndGetUint16Array(DCM_PixelData, words).bad() || !words) continue;
        ASSERT_TRUE(ds.findAndGetUint16(DCM_Rows, rows).good() && ds.findAndGetUint16(DCM_Columns, columns).good() &&
                    ds.findAndGetUint16(DCM_BitsStored, bitsStored).good() &&
                    ds.findAndGetUint16(DCM_PixelRepresentation, representation).good());
        ASSERT_EQ(representation, 0) << entry.path();
        // The stored bits (High Bit = Bits Stored - 1); the importer masks
        // whatever lies above them in the uncompressed original.
        testing::J2kSamples samples{columns, rows, 1, bitsStored, false, {}, 0};
        for (std::size_t p = 0; p < std::size_t{rows} * columns; ++p)
            samples.values.push_back(words[p] & ((1 << bitsStored) - 1));
        const std::vector<std::uint8_t> codestream = testing::encodeJ2k(samples);
        ASSERT_FALSE(codestream.empty());
        auto* sequence = new DcmPixelSequence(DCM_PixelSequenceTag);
        sequence->insert(new DcmPixelItem(DCM_PixelItemTag));
        DcmOffsetList offsets;
        ASSERT_TRUE(sequence
                        ->storeCompressedFrame(offsets, const_cast<Uint8*>(codestream.data()),
                                               static_cast<Uint32>(codestream.size()), 0)
                        .good());
        auto* pixelData = new DcmPixelData(DCM_PixelData);
        pixelData->putOriginalRepresentation(EXS_JPEG2000LosslessOnly, nullptr, sequence);
        ASSERT_TRUE(ds.insert(pixelData, true).good());
        const fs::path target = coded / entry.path().filename();
        ASSERT_TRUE(file.saveFile(target.string().c_str(), EXS_JPEG2000LosslessOnly).good()) << target;
        ++slices;
    }
    ASSERT_EQ(slices, 54);
    const auto original = testing::runImport({dicomData("phantom-tilt").string(), (dir / "original").string()}, dir);
    const auto decoded = testing::runImport({coded.string(), (dir / "decoded").string()}, dir);
    ASSERT_EQ(original.exitCode, 0) << original.err;
    ASSERT_EQ(decoded.exitCode, 0) << decoded.err;
    const auto checksumOf = [](const fs::path& caseDir) {
        const std::vector<std::uint8_t> bytes = testing::readBytes(caseDir / "case.json");
        const std::string text(bytes.begin(), bytes.end());
        const auto at = text.find("xxh64:");
        return at == std::string::npos ? std::string() : text.substr(at, 22);
    };
    EXPECT_EQ(checksumOf(dir / "decoded"), checksumOf(dir / "original"));
    EXPECT_EQ(checksumOf(dir / "original"), "xxh64:30b3abc959267f06");  // the figure issue 15 quotes
}

// Hostile frames: each is refused with a sentence that names the file and
// says what disagrees; none crashes.
TEST(Jpeg2000ImportTest, DamagedOrInconsistentCodestreamsAreRefusedNamingTheFile) {
    StoredSeries base;
    base.slices = 1;
    base.value = noiseIn(16, true);
    const auto valid = testing::encodeJ2k(base.samples(0));
    struct Row {
        const char* what;
        std::function<void(StoredSeries&)> header;  // what the DICOM header declares instead
        std::function<std::vector<std::uint8_t>()> frame;
        const char* mentions;
    };
    const Row rows[] = {
        {"a truncated codestream",
         {},
         [&] { return std::vector<std::uint8_t>(valid.begin(), valid.begin() + valid.size() / 2); },
         "truncated or damaged"},
        {"a codestream larger than Rows and Columns", [](StoredSeries& s) { s.rows = 16; }, [&] { return valid; },
         "is a JPEG 2000 image of 40 x 32 pixels but (0028,0011) Columns and (0028,0010) Rows "
         "say 40 x 16"},
        {"three components",
         {},
         [&] {
             testing::J2kSamples rgb = base.samples(0);
             rgb.components = 3;
             rgb.values.resize(rgb.values.size() * 3, 7);
             return testing::encodeJ2k(rgb);
         },
         "with 3 components"},
        {"tiles of 4 x 4 pixels",
         {},
         [&] {
             testing::J2kSamples tiled = base.samples(0);
             tiled.tileSide = 4;
             return testing::encodeJ2k(tiled);
         },
         "cut into 80 tiles of 4 x 4"},
        {"values beyond Bits Stored", [](StoredSeries& s) { s.bitsStored = 12; }, [&] { return valid; },
         "that (0028,0101) Bits Stored = 12 allows"},
        {"samples wider than Bits Allocated",
         [](StoredSeries& s) {
             s.bitsAllocated = 8;
             s.bitsStored = 8;
         },
         [&] { return valid; }, "holds JPEG 2000 samples of 16 bits, which do not fit the 8 bits allocated"},
        {"unsigned samples for a signed header",
         {},
         [&] {
             testing::J2kSamples u = base.samples(0);
             u.isSigned = false;
             for (int& v : u.values) v += 32768;
             return testing::encodeJ2k(u);
         },
         "holds unsigned JPEG 2000 samples but (0028,0103) Pixel Representation is 1"},
        {"garbage bytes",
         {},
         [] {
             std::mt19937 random(15);
             std::vector<std::uint8_t> bytes(4000);
             for (auto& b : bytes) b = static_cast<std::uint8_t>(random());
             return bytes;
         },
         "not JPEG 2000"},
        {"garbage after a valid SIZ marker",
         {},
         [&] {
             std::vector<std::uint8_t> bytes(valid.begin(), valid.begin() + 60);
             std::mt19937 random(16);
             for (int i = 0; i < 3000; ++i) bytes.push_back(static_cast<std::uint8_t>(random()));
             return bytes;
         },
         "JPEG 2000 frame"},
    };
    for (const Row& row : rows) {
        SCOPED_TRACE(row.what);
        TempDir dir;
        StoredSeries declared = base;
        if (row.header) row.header(declared);
        Encapsulation how;
        how.frame = [&](int) { return row.frame(); };
        testing::writeStoredSeries(dir / "bad", declared, how);
        auto imported = importFolder(dir / "bad");
        ASSERT_FALSE(imported.ok());
        EXPECT_TRUE(mentions(imported.error().message, row.mentions)) << imported.error().message;
        EXPECT_TRUE(mentions(imported.error().message, (dir / "bad" / "IM1").string())) << imported.error().message;
    }
}

// HTJ2K (PS3.5 A.4.11): real HTJ2K codestreams from ojph_compress, and a
// Part-1 codestream under each HTJ2K UID (valid: HTJ2K decoders accept
// Part 1), each as the uncompressed series; the lossy syntaxes say so.
// Debian 12's OpenJPH 0.9 codes negative samples in a way no other decoder
// reads back (OpenJPH issue #102, fixed later), so its HTJ2K rows are
// unsigned; signed data goes through the Part-1 rows.
TEST(Jpeg2000ImportTest, Htj2kSeriesImportToTheVoxelsOfTheUncompressedSeries) {
    struct Row {
        const char* what;
        const char* uid;
        bool blockCodedHt;  // ojph_compress, else OpenJPEG's Part-1 encoder
        int bitsAllocated;
        int bitsStored;
        bool isSigned;
        bool lossyWarning;
    };
    const Row rows[] = {
        {"HTJ2K lossless, 12 of 16 bits unsigned", "1.2.840.10008.1.2.4.201", true, 16, 12, false, false},
        {"HTJ2K lossless RPCL, 8 bits unsigned", "1.2.840.10008.1.2.4.202", true, 8, 8, false, false},
        {"HTJ2K, 16 bits unsigned", "1.2.840.10008.1.2.4.203", true, 16, 16, false, true},
        {"Part 1 under HTJ2K lossless", "1.2.840.10008.1.2.4.201", false, 16, 16, true, false},
        {"Part 1 under HTJ2K lossless RPCL", "1.2.840.10008.1.2.4.202", false, 16, 12, false, false},
        {"Part 1 under HTJ2K", "1.2.840.10008.1.2.4.203", false, 16, 16, true, true},
        {"Part 1 under JPEG 2000", "1.2.840.10008.1.2.4.91", false, 8, 8, true, true},
    };
    for (const Row& row : rows) {
        SCOPED_TRACE(row.what);
        TempDir scratch;
        StoredSeries series;
        series.bitsAllocated = row.bitsAllocated;
        series.bitsStored = row.bitsStored;
        series.isSigned = row.isSigned;
        series.multiFrame = true;
        series.value = noiseIn(row.bitsStored, row.isSigned);
        Encapsulation how;
        how.transferSyntax = row.uid;
        if (row.blockCodedHt)
            how.frame = [&](int k) { return testing::encodeHtj2k(series.samples(k), scratch.path()); };
        const auto imported = expectSameAsUncompressed(series, how);
        ASSERT_TRUE(imported);
        const bool warned =
            std::any_of(imported->info.warnings.begin(), imported->info.warnings.end(),
                        [&](const std::string& w) { return mentions(w, "lossy") && mentions(w, row.uid); });
        EXPECT_EQ(warned, row.lossyWarning);
    }
}

}  // namespace
}  // namespace volfocus::io
