#include "io/DicomImport.h"

#include "DicomTestSupport.h"
#include "core/CtaPhantom.h"
#include "core/Format.h"
#include "io/DicomExport.h"
#include "io/DicomScan.h"

#include <dcmtk/dcmdata/dcddirif.h>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <cmath>
#include <functional>

namespace volfocus::io {
namespace {

using testing::dicomData;
using testing::TempDir;
using testing::trailingWords;

bool mentions(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

Result<ImportedCase> importPath(const std::filesystem::path& source, std::vector<std::string>* notes = nullptr) {
    auto scan = scanDicom(source);
    if (!scan) return scan.error();
    std::vector<std::string> chosenNotes;
    auto series = chooseSeries(*scan, std::nullopt, chosenNotes);
    if (!series) return series.error();
    if (notes) {
        *notes = scan->notes;
        notes->insert(notes->end(), chosenNotes.begin(), chosenNotes.end());
    }
    return importDicomSeries(*series.value());
}

// ../shared/data/dicom/ts: one slice in nine transfer syntaxes; 2 to 9 must
// decode to exactly the pixels of 1 (explicit VR little endian).
TEST(DicomImportTest, EveryTransferSyntaxDecodesToThePixelsOfTheUncompressedSlice) {
    auto reference = importPath(dicomData("ts/1.dcm"));
    ASSERT_TRUE(reference.ok()) << reference.error().message;
    const Volume& ref = reference->volume;
    EXPECT_EQ(ref.dimensions(), glm::ivec3(384, 384, 1));
    // 1.dcm's own pixel words, read straight from the end of the file:
    // 12 bits stored, unsigned, no rescale.
    const auto words = trailingWords(dicomData("ts/1.dcm"), 384 * 384);
    for (std::size_t p = 0; p < words.size(); ++p) {
        ASSERT_EQ(ref.voxels()[p], words[p] & 0x0FFF) << "pixel " << p;
    }
    EXPECT_GT(ref.huRange().max, 1000);

    struct Row {
        const char* file;
        const char* syntax;
    };
    const Row rows[] = {
        {"ts/2.dcm", "implicit VR little endian"},
        {"ts/3.dcm", "explicit VR big endian"},
        {"ts/4.dcm", "RLE lossless"},
        {"ts/5.dcm", "JPEG lossless, first-order prediction"},
        {"ts/6.dcm", "JPEG lossless"},
        {"ts/7.dcm", "JPEG-LS lossless"},
        {"ts/8.dcm", "JPEG-LS lossless (dcmcjpls)"},
        {"ts/9.dcm", "JPEG 2000 lossless (OpenJPEG)"},
    };
    for (const Row& row : rows) {
        SCOPED_TRACE(row.syntax);
        auto imported = importPath(dicomData(row.file));
        ASSERT_TRUE(imported.ok()) << imported.error().message;
        EXPECT_EQ(imported->volume.dimensions(), ref.dimensions());
        EXPECT_TRUE(std::ranges::equal(imported->volume.voxels(), ref.voxels()));
        EXPECT_EQ(imported->volume.geometry().voxelToLps, ref.geometry().voxelToLps);
    }
}

// A lossy syntax says so in the case's warnings; a lossless one does not.
// 1.dcm is compressed here by DCMTK's own dcmcjpeg (JPEG extended, 12 bits).
TEST(DicomImportTest, ImagesStoredLossyAreWarnedAbout) {
    TempDir dir;
    const std::string lossy = (dir / "lossy.dcm").string();
    const std::string command = "dcmcjpeg +ee " + testing::quoted(dicomData("ts/1.dcm").string()) + " " +
                                testing::quoted(lossy) + " >/dev/null 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
    const auto stored = [](const Result<ImportedCase>& imported) {
        return std::count_if(imported->info.warnings.begin(), imported->info.warnings.end(),
                             [](const std::string& w) { return mentions(w, "lossy compression"); });
    };
    auto jpeg = importPath(lossy);
    auto lossless = importPath(dicomData("ts/9.dcm"));
    ASSERT_TRUE(jpeg.ok() && lossless.ok());
    EXPECT_EQ(stored(jpeg), 1);
    EXPECT_EQ(stored(lossless), 0);
    EXPECT_TRUE(std::any_of(jpeg->info.warnings.begin(), jpeg->info.warnings.end(),
                            [](const std::string& w) { return mentions(w, "1.2.840.10008.1.2.4.51"); }));
}

// ../shared/data/dicom/12bit (see its README): the unused high bits hold
// junk that must be masked; stripes of 0x0F0F and 0xFFFF read 3855 and 4095
// unsigned, -241 and -1 signed (sign bit at High Bit 11).
TEST(DicomImportTest, TwelveBitPixelsAreMaskedAndSignExtendedAtHighBit) {
    auto plain = importPath(dicomData("12bit/12bitUnsigned.dcm"));
    auto striped = importPath(dicomData("12bit/12bitUnsigned_0x0F0F.dcm"));
    auto signedStriped = importPath(dicomData("12bit/12bitSigned_0x0F0F.dcm"));
    ASSERT_TRUE(plain.ok() && striped.ok() && signedStriped.ok());
    const auto u = plain->volume.voxels();
    const auto s = striped->volume.voxels();
    const auto sg = signedStriped->volume.voxels();
    ASSERT_EQ(u.size(), s.size());
    std::size_t stripes = 0;
    std::size_t negative = 0;
    for (std::size_t p = 0; p < u.size(); ++p) {
        ASSERT_GE(u[p], 0);
        ASSERT_LE(u[p], 4095);
        if (s[p] != u[p]) {
            ++stripes;
            ASSERT_TRUE(s[p] == 3855 || s[p] == 4095) << "pixel " << p << " is " << s[p];
        }
        // The same stored bits read as 12-bit two's complement.
        const int expected = s[p] >= 2048 ? s[p] - 4096 : s[p];
        ASSERT_EQ(sg[p], expected) << "pixel " << p;
        negative += sg[p] < 0 ? 1u : 0u;
    }
    EXPECT_GT(stripes, 100u);
    EXPECT_EQ(std::count(sg.begin(), sg.end(), int16_t{-241}), std::count(s.begin(), s.end(), int16_t{3855}));
    EXPECT_GT(negative, stripes);  // the bright regions above 2047 turn negative too
    // 42 words of the plain file have junk in bit 12: masking keeps them in range.
    const auto words = trailingWords(dicomData("12bit/12bitUnsigned.dcm"), u.size());
    EXPECT_GT(std::count_if(words.begin(), words.end(), [](std::uint16_t w) { return w > 0x0FFF; }), 0);
}

// Modality LUT and polarity: (0028,1052/1053) and MONOCHROME1, applied on a
// copy of 1.dcm (MR, 12 bits unsigned).
TEST(DicomImportTest, RescaleAndMonochrome1AreApplied) {
    TempDir dir;
    auto reference = importPath(dicomData("ts/1.dcm"));
    ASSERT_TRUE(reference.ok());
    const auto ref = reference->volume.voxels();
    struct Row {
        const char* what;
        std::vector<std::pair<DcmTagKey, std::string>> edits;
        std::function<int(int)> expected;
        const char* warning;
    };
    const Row rows[] = {
        {"rescale", {{DCM_RescaleSlope, "2"}, {DCM_RescaleIntercept, "-100"}}, [](int v) { return 2 * v - 100; }, ""},
        {"MONOCHROME1", {{DCM_PhotometricInterpretation, "MONOCHROME1"}}, [](int v) { return 4095 - v; }, "inverted"},
        {"overflow",
         {{DCM_RescaleSlope, "20"}, {DCM_RescaleIntercept, "0"}},
         [](int v) { return std::min(20 * v, 32767); },
         "clamped"},
    };
    for (const Row& row : rows) {
        SCOPED_TRACE(row.what);
        const auto file = dir / (std::string(row.what) + ".dcm");
        std::filesystem::copy_file(dicomData("ts/1.dcm"), file);
        for (const auto& [tag, value] : row.edits) testing::editDicom(file, tag, value);
        auto imported = importPath(file);
        ASSERT_TRUE(imported.ok()) << imported.error().message;
        const auto v = imported->volume.voxels();
        for (std::size_t p = 0; p < v.size(); ++p) ASSERT_EQ(v[p], row.expected(ref[p])) << "pixel " << p;
        if (*row.warning) {
            EXPECT_TRUE(std::any_of(imported->info.warnings.begin(), imported->info.warnings.end(),
                                    [&](const std::string& w) { return mentions(w, row.warning); }));
        }
    }
}

// ../shared/data/dicom/phantom-tilt: 54 slices named I10 ... I540 (name
// order is not slice order), a DIRFILE that is not an image, and an 18.5
// degree gantry tilt in Image Orientation (Patient).
TEST(DicomImportTest, TiltedPhantomIsSortedByPositionAndResampledOntoARegularGrid) {
    std::vector<std::string> notes;
    auto imported = importPath(dicomData("phantom-tilt"), &notes);
    ASSERT_TRUE(imported.ok()) << imported.error().message;
    EXPECT_TRUE(std::any_of(notes.begin(), notes.end(), [](const std::string& n) {
        return mentions(n, "DIRFILE") && mentions(n, "not an image");
    }));
    const Volume& v = imported->volume;
    const CaseInfo& info = imported->info;
    EXPECT_TRUE(info.resampled);
    EXPECT_EQ(info.patientName, "HEAD");
    EXPECT_EQ(info.patientId, "PLASTIC");
    EXPECT_EQ(info.modality, "CT");
    EXPECT_EQ(info.sourceFiles, 54);
    EXPECT_TRUE(std::any_of(info.warnings.begin(), info.warnings.end(),
                            [](const std::string& w) { return mentions(w, "18.5 degrees"); }));

    // The DICOM geometry: rows along +x, columns along (0, 0.948, -0.317),
    // slices 2.5 mm apart in z, so 2.5 cos(18.5 deg) mm along the normal and
    // 1.6443 pixels sideways per slice.
    const glm::dvec3 column{0.0, 0.9483237, -0.3173047};
    const double pixel = 0.482421875;
    const double shiftPerSlice = 2.5 * column.z / pixel;
    EXPECT_EQ(v.dimensions(), glm::ivec3(512, 512 + 88, 54));
    EXPECT_DOUBLE_EQ(v.spacingMm().x, pixel);
    EXPECT_DOUBLE_EQ(v.spacingMm().y, pixel);
    EXPECT_NEAR(v.spacingMm().z, 2.5 * 0.9483237, 1e-6);
    EXPECT_TRUE(validateGeometry(v.geometry()).ok());

    // Image Position (Patient) of the first (I10) and last (I540) slice lie
    // on slice 0 and slice 53 of the grid.
    const glm::dmat4 lpsToVoxel = glm::inverse(v.geometry().voxelToLps);
    const glm::dvec3 first(lpsToVoxel * glm::dvec4(-123.5, -15.64097, 742.345191756896, 1.0));
    const glm::dvec3 last(lpsToVoxel * glm::dvec4(-123.5, -15.64097, 874.845191756896, 1.0));
    EXPECT_NEAR(first.x, 0.0, 1e-6);
    EXPECT_NEAR(first.y, 88.0, 1e-4);
    EXPECT_NEAR(first.z, 0.0, 1e-6);
    EXPECT_NEAR(last.x, 0.0, 1e-6);
    EXPECT_NEAR(last.y, 88.0 + 53 * shiftPerSlice, 1e-3);
    EXPECT_NEAR(last.z, 53.0, 1e-4);

    // Each output slice k holds the file of the k-th position, I{10 (k + 1)}:
    // its rows, shifted by the tilt and interpolated between neighbours.
    const std::size_t rowPixels = 512;
    for (const int k : {0, 1, 9, 30, 53}) {
        SCOPED_TRACE(k);
        const auto words = trailingWords(dicomData("phantom-tilt/I" + std::to_string(10 * (k + 1))), 512 * 512);
        const auto source = [&](int x, int y) {
            return static_cast<double>(words[static_cast<std::size_t>(y) * rowPixels + static_cast<std::size_t>(x)] &
                                       0x0FFF) -
                   1024.0;
        };
        double worst = 0.0;
        for (int j = 0; j < v.dimensions().y; ++j) {
            const double y = j - 88.0 - k * shiftPerSlice;
            if (y < 0.0 || y > 511.0) continue;
            const int y0 = std::min(static_cast<int>(y), 510);
            const double f = y - y0;
            for (int i = 0; i < 512; i += 3) {
                const double expected = (1 - f) * source(i, y0) + f * source(i, y0 + 1);
                worst = std::max(worst, std::abs(v.at(i, j, k) - expected));
            }
        }
        // Rounding to whole HU, plus the 7-digit direction cosines of the
        // DICOM text over edges of up to ~1000 HU per pixel.
        EXPECT_LE(worst, 1.0);
    }
}

// The tilt set's DIRFILE is a DICOMDIR whose records point into folders
// (S21610\S2010\I420) that were flattened away: the files beside it are used.
TEST(DicomImportTest, AFlattenedCdIsFoundThroughItsDicomDir) {
    auto scan = scanDicom(dicomData("phantom-tilt/DIRFILE"));
    ASSERT_TRUE(scan.ok()) << scan.error().message;
    EXPECT_EQ(scan->filesExamined, 54);
    ASSERT_EQ(scan->series.size(), 1u);
    EXPECT_EQ(scan->series.front().frames.size(), 54u);
    EXPECT_TRUE(scan->notes.empty());  // LICENSE is not listed, so not even looked at
}

// Small and full size (512 x 512 x 183, 96 MB: the end-to-end case of the
// issue); the full one takes a few seconds.
class PhantomRoundTripTest : public ::testing::TestWithParam<CtaPhantomSize> {};

TEST_P(PhantomRoundTripTest, ThroughADicomSeriesWithIdenticalVoxelsAndGeometry) {
    TempDir dir;
    auto phantom = makeCtaPhantom(ctaPhantomParams(GetParam()));
    ASSERT_TRUE(phantom.ok());
    CaseInfo info;
    info.patientName = "PHANTOM^CTA";
    info.patientId = "RT-1";
    info.modality = "CT";
    auto written = writeDicomSeries(dir / "series", phantom->volume, info);
    ASSERT_TRUE(written.ok()) << written.error().message;
    EXPECT_EQ(written.value(), phantom->volume.dimensions().z);
    auto imported = importPath(dir / "series");
    ASSERT_TRUE(imported.ok()) << imported.error().message;
    EXPECT_FALSE(imported->info.resampled);
    EXPECT_EQ(imported->info.patientId, "RT-1");
    EXPECT_EQ(imported->volume.dimensions(), phantom->volume.dimensions());
    EXPECT_TRUE(std::ranges::equal(imported->volume.voxels(), phantom->volume.voxels()));
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            EXPECT_NEAR(imported->volume.geometry().voxelToLps[c][r], phantom->volume.geometry().voxelToLps[c][r],
                        1e-6);
}

INSTANTIATE_TEST_SUITE_P(Sizes, PhantomRoundTripTest, ::testing::Values(CtaPhantomSize::Small, CtaPhantomSize::Full),
                         [](const ::testing::TestParamInfo<CtaPhantomSize>& size) {
                             return size.param == CtaPhantomSize::Full ? std::string("Full") : std::string("Small");
                         });

// A CD: images in a sub-folder with short names, found through the DICOMDIR
// (0004,1220), which also decides what belongs: a stray file is not read.
TEST(DicomImportTest, ADicomDirLeadsToItsImages) {
    TempDir dir;
    CtaPhantomParams p = ctaPhantomParams(CtaPhantomSize::Tiny);
    p.dimensions = {32, 32, 10};
    p.extentMm = {230.0, 230.0, 60.0};
    auto phantom = makeCtaPhantom(p);
    ASSERT_TRUE(phantom.ok());
    CaseInfo info;
    info.modality = "CT";
    info.patientId = "CD-1";
    info.patientName = "CD^PATIENT";
    info.studyDate = "20260102";
    ASSERT_TRUE(writeDicomSeries(dir / "DICOM", phantom->volume, info).ok());
    DicomDirInterface dicomdir;
    dicomdir.enableInventMode(OFTrue);  // invent what the General Purpose profile needs
    ASSERT_TRUE(
        dicomdir.createNewDicomDir(DicomDirInterface::AP_GeneralPurpose, (dir / "DICOMDIR").string().c_str()).good());
    for (int k = 1; k <= 10; ++k) {
        const std::string id = "DICOM/IM" + std::to_string(k);
        ASSERT_TRUE(dicomdir.addDicomFile(id.c_str(), dir.path().string().c_str()).good()) << id;
    }
    ASSERT_TRUE(dicomdir.writeDicomDir().good());
    std::filesystem::copy_file(dicomData("ts/1.dcm"), dir / "DICOM" / "STRAY");

    auto scan = scanDicom(dir / "DICOMDIR");
    ASSERT_TRUE(scan.ok()) << scan.error().message;
    EXPECT_EQ(scan->filesExamined, 10);
    ASSERT_EQ(scan->series.size(), 1u);
    auto imported = importDicomSeries(scan->series.front());
    ASSERT_TRUE(imported.ok()) << imported.error().message;
    EXPECT_TRUE(std::ranges::equal(imported->volume.voxels(), phantom->volume.voxels()));
}

// An enhanced multi-frame CT: one file, frames in any order, geometry in
// the functional groups (PS3.3 C.7.6.16).
TEST(DicomImportTest, AMultiFrameImageIsSortedByItsPerFramePositions) {
    TempDir dir;
    CtaPhantomParams p = ctaPhantomParams(CtaPhantomSize::Tiny);
    p.dimensions = {24, 20, 8};
    p.extentMm = {230.0, 230.0, 60.0};
    auto phantom = makeCtaPhantom(p);
    ASSERT_TRUE(phantom.ok());
    const Volume& v = phantom->volume;
    const glm::ivec3 n = v.dimensions();
    DcmFileFormat file;
    DcmDataset& ds = *file.getDataset();
    ds.putAndInsertString(DCM_SOPClassUID, UID_EnhancedCTImageStorage);
    ds.putAndInsertString(DCM_SOPInstanceUID, "1.2.826.0.1.3680043.10.1234.500");
    ds.putAndInsertString(DCM_SeriesInstanceUID, "1.2.826.0.1.3680043.10.1234.501");
    ds.putAndInsertString(DCM_Modality, "CT");
    ds.putAndInsertString(DCM_NumberOfFrames, std::to_string(n.z).c_str());
    ds.putAndInsertUint16(DCM_Rows, static_cast<Uint16>(n.y));
    ds.putAndInsertUint16(DCM_Columns, static_cast<Uint16>(n.x));
    ds.putAndInsertUint16(DCM_SamplesPerPixel, 1);
    ds.putAndInsertString(DCM_PhotometricInterpretation, "MONOCHROME2");
    ds.putAndInsertUint16(DCM_BitsAllocated, 16);
    ds.putAndInsertUint16(DCM_BitsStored, 16);
    ds.putAndInsertUint16(DCM_HighBit, 15);
    ds.putAndInsertUint16(DCM_PixelRepresentation, 1);
    DcmItem* shared = nullptr;
    ASSERT_TRUE(ds.findOrCreateSequenceItem(DCM_SharedFunctionalGroupsSequence, shared, 0).good());
    DcmItem* item = nullptr;
    shared->findOrCreateSequenceItem(DCM_PlaneOrientationSequence, item, 0);
    item->putAndInsertString(DCM_ImageOrientationPatient, "1\\0\\0\\0\\1\\0");
    shared->findOrCreateSequenceItem(DCM_PixelMeasuresSequence, item, 0);
    item->putAndInsertString(DCM_PixelSpacing, format("{}\\{}", v.spacingMm().y, v.spacingMm().x).c_str());
    shared->findOrCreateSequenceItem(DCM_PixelValueTransformationSequence, item, 0);
    item->putAndInsertString(DCM_RescaleIntercept, "0");
    item->putAndInsertString(DCM_RescaleSlope, "1");
    // Frames stored top down: frame f holds slice n.z - 1 - f.
    std::vector<Uint16> pixels;
    for (int f = 0; f < n.z; ++f) {
        const int k = n.z - 1 - f;
        DcmItem* perFrame = nullptr;
        ASSERT_TRUE(ds.findOrCreateSequenceItem(DCM_PerFrameFunctionalGroupsSequence, perFrame, f).good());
        perFrame->findOrCreateSequenceItem(DCM_PlanePositionSequence, item, 0);
        const glm::dvec3 pos(v.geometry().voxelToLps * glm::dvec4(0, 0, k, 1));
        item->putAndInsertString(DCM_ImagePositionPatient, format("{}\\{}\\{}", pos.x, pos.y, pos.z).c_str());
        for (int j = 0; j < n.y; ++j)
            for (int i = 0; i < n.x; ++i) pixels.push_back(static_cast<Uint16>(v.at(i, j, k)));
    }
    ds.putAndInsertUint16Array(DCM_PixelData, pixels.data(), static_cast<unsigned long>(pixels.size()));
    ASSERT_TRUE(file.saveFile((dir / "enhanced.dcm").string().c_str(), EXS_LittleEndianExplicit).good());

    auto imported = importPath(dir / "enhanced.dcm");
    ASSERT_TRUE(imported.ok()) << imported.error().message;
    EXPECT_EQ(imported->volume.dimensions(), n);
    EXPECT_FALSE(imported->info.resampled);
    EXPECT_TRUE(std::ranges::equal(imported->volume.voxels(), v.voxels()));
    EXPECT_NEAR(imported->volume.spacingMm().z, v.spacingMm().z, 1e-4);
}

// Series edited into the shapes a real archive produces.
class BrokenSeriesTest : public ::testing::Test {
protected:
    void SetUp() override {
        CtaPhantomParams p = ctaPhantomParams(CtaPhantomSize::Tiny);
        p.dimensions = {32, 32, 12};
        p.extentMm = {230.0, 230.0, 60.0};
        auto phantom = makeCtaPhantom(p);
        ASSERT_TRUE(phantom.ok()) << phantom.error().message;
        volume_ = std::make_unique<Volume>(std::move(phantom->volume));
        info_.modality = "CT";
        info_.seriesUid = "1.2.826.0.1.3680043.10.1234.1";
        info_.seriesNumber = 1;
        ASSERT_TRUE(writeDicomSeries(series(), *volume_, info_).ok());
    }
    std::filesystem::path series() const { return dir_ / "series"; }
    std::filesystem::path slice(int n) const { return series() / ("IM" + std::to_string(n)); }

    TempDir dir_;
    std::unique_ptr<Volume> volume_;
    CaseInfo info_;
};

TEST_F(BrokenSeriesTest, AMissingSliceIsRefusedWithTheGap) {
    std::filesystem::remove(slice(6));
    auto imported = importPath(series());
    ASSERT_FALSE(imported.ok());
    EXPECT_TRUE(mentions(imported.error().message, "Slice 6 ("));
    EXPECT_TRUE(mentions(imported.error().message, "IM7"));
    EXPECT_TRUE(mentions(imported.error().message, "10 mm from slice 5")) << imported.error().message;
    EXPECT_TRUE(mentions(imported.error().message, "spacing is 5 mm"));
}

TEST_F(BrokenSeriesTest, ATruncatedSliceFailsTheImportNamingTheFile) {
    const auto size = std::filesystem::file_size(slice(5));
    std::filesystem::resize_file(slice(5), size - 700);
    auto imported = importPath(series());
    ASSERT_FALSE(imported.ok());
    EXPECT_TRUE(mentions(imported.error().message, "IM5")) << imported.error().message;
    EXPECT_TRUE(mentions(imported.error().message, "truncated")) << imported.error().message;
}

TEST_F(BrokenSeriesTest, ACopiedFileIsIgnoredButTwoImagesInOnePlaceAreRefused) {
    std::filesystem::copy_file(slice(3), series() / "copy-of-IM3");
    auto withCopy = importPath(series());
    ASSERT_TRUE(withCopy.ok()) << withCopy.error().message;
    EXPECT_EQ(withCopy->volume.dimensions().z, 12);
    EXPECT_TRUE(std::any_of(withCopy->info.warnings.begin(), withCopy->info.warnings.end(),
                            [](const std::string& w) { return mentions(w, "copy-of-IM3"); }));

    testing::editDicom(series() / "copy-of-IM3", DCM_SOPInstanceUID, "1.2.826.0.1.3680043.10.1234.99");
    auto clash = importPath(series());
    ASSERT_FALSE(clash.ok());
    EXPECT_TRUE(mentions(clash.error().message, "two different slices in one place")) << clash.error().message;
}

TEST_F(BrokenSeriesTest, UnevenSpacingIsResampledAndSaysSo) {
    // Slice 7 moved 1 mm up: gaps of 6 and 4 mm around it.
    const glm::dvec3 p(volume_->geometry().voxelToLps * glm::dvec4(0, 0, 6, 1));
    testing::editDicom(slice(7), DCM_ImagePositionPatient, format("{}\\{}\\{}", p.x, p.y, p.z + 1.0));
    auto imported = importPath(series());
    ASSERT_TRUE(imported.ok()) << imported.error().message;
    EXPECT_TRUE(imported->info.resampled);
    EXPECT_EQ(imported->volume.dimensions().z, 12);
    EXPECT_TRUE(std::any_of(imported->info.warnings.begin(), imported->info.warnings.end(),
                            [](const std::string& w) { return mentions(w, "spacing varies"); }));
    // Slice 6 of the grid lies 1/6 of the way from the moved slice's
    // predecessor to it.
    const Volume& v = imported->volume;
    const int i = 16, j = 16;
    const double expected = volume_->at(i, j, 5) + (volume_->at(i, j, 6) - volume_->at(i, j, 5)) * (5.0 / 6.0);
    EXPECT_NEAR(v.at(i, j, 6), expected, 0.5 + 1e-9);
}

// Series whose spacing changes along the stack, written slice by slice.
std::vector<double> repeated(std::initializer_list<std::pair<int, double>> runs) {
    std::vector<double> steps;
    for (const auto& [count, mm] : runs) steps.insert(steps.end(), static_cast<std::size_t>(count), mm);
    return steps;
}

// Slice k holds this plane of HU at column u, row w: distinct between
// slices and linear within each, so that every resampled voxel can be
// predicted exactly from the DICOM geometry.
double planeHu(std::size_t k, double u, double w) { return 100.0 * static_cast<double>(k) + 10.0 * u + 3.0 * w; }

// A head CT as a GE scanner writes one: slices `stepsMm` apart along their
// normal, the gantry tilted by `tiltDegrees` (the column direction leans
// out of the axial plane, the table moves along z), Slice Thickness
// (0018,0050) following the spacing.
testing::SliceSeries headSeries(const std::vector<double>& stepsMm, double tiltDegrees) {
    const double tilt = tiltDegrees * 3.14159265358979323846 / 180.0;
    testing::SliceSeries s;
    s.column = {0.0, std::cos(tilt), -std::sin(tilt)};
    double z = 30.0;
    for (std::size_t k = 0; k <= stepsMm.size(); ++k) {
        s.positions.push_back({-8.0, -12.0, z});
        if (k < stepsMm.size()) z += stepsMm[k] / std::cos(tilt);
        const double before = k > 0 ? stepsMm[k - 1] : 0.0;
        s.thicknessMm.push_back(std::max(before, k < stepsMm.size() ? stepsMm[k] : 0.0));
    }
    s.hu = [](int k, int i, int j) { return static_cast<int>(planeHu(static_cast<std::size_t>(k), i, j)); };
    return s;
}

// Each output plane lies between two slices of the series along their
// normal, and each voxel whose LPS point (voxel-to-LPS of the case) falls
// on both holds the linear interpolation of the two, each read where the
// point projects onto it.
void expectVoxelsInterpolateTheBracketingSlices(const Volume& v, const testing::SliceSeries& s) {
    const glm::dvec3 normal = glm::normalize(glm::cross(s.row, s.column));
    std::vector<double> along;
    for (const glm::dvec3& p : s.positions) along.push_back(glm::dot(p, normal));
    const auto onSlice = [&](std::size_t m, const glm::dvec3& point, double& hu) {
        const glm::dvec3 d = point - s.positions[m];
        const double u = glm::dot(d, s.row) / s.pixelMm;
        const double w = glm::dot(d, s.column) / s.pixelMm;
        hu = planeHu(m, u, w);
        return u >= 0.0 && u <= s.columns - 1 && w >= 0.0 && w <= s.rows - 1;
    };
    const glm::ivec3 n = v.dimensions();
    long checked = 0;
    double worst = 0.0;
    for (int k = 0; k < n.z; ++k) {
        const glm::dvec3 centre(v.geometry().voxelToLps * glm::dvec4(0, 0, k, 1));
        const double a = glm::dot(centre, normal);
        const auto above = std::upper_bound(along.begin(), along.end(), a - 1e-6);
        const std::size_t m =
            std::clamp<std::size_t>(static_cast<std::size_t>(above - along.begin()), 1, along.size() - 1) - 1;
        const double t = (a - along[m]) / (along[m + 1] - along[m]);
        ASSERT_GE(t, -1e-6) << "plane " << k << " lies before the first slice";
        ASSERT_LE(t, 1.0 + 1e-6) << "plane " << k << " lies past the last slice";
        for (int j = 0; j < n.y; ++j)
            for (int i = 0; i < n.x; ++i) {
                const glm::dvec3 point(v.geometry().voxelToLps * glm::dvec4(i, j, k, 1));
                double first = 0.0;
                double second = 0.0;
                if (!onSlice(m, point, first) || !onSlice(m + 1, point, second)) continue;
                worst = std::max(worst, std::abs(v.at(i, j, k) - ((1.0 - t) * first + t * second)));
                ++checked;
            }
    }
    EXPECT_LE(worst, 0.5 + 1e-6);  // rounded to whole HU
    EXPECT_GT(checked, static_cast<long>(n.z) * s.columns * s.rows / 2);
}

TEST(DicomImportTest, ASeriesWhoseSpacingChangesIsResampledAtItsFinestSpacingOntoTheDicomGeometry) {
    struct Case {
        const char* what;
        std::vector<double> stepsMm;
        double tiltDegrees;
        double finestMm;
        std::vector<const char*> warnings;  // a part of each warning, in order
    };
    const auto geHead = repeated({{13, 4.0}, {1, 1.08}, {13, 7.0}});
    const char* geChange = "The slice spacing changes: slices 1 to 14 are 4 mm apart, slices 15 to 28 7 mm apart "
                           "(starting 53.08 mm from slice 1); the slices were resampled onto a regular grid 4 mm "
                           "apart";
    const Case cases[] = {
        {"once: 14 slices 4 mm apart, a 1.08 mm step, 14 slices 7 mm apart", geHead, 0.0, 4.0, {geChange}},
        {"twice: 2.5, then 5, then 2.5 mm",
         repeated({{5, 2.5}, {4, 5.0}, {5, 2.5}}),
         0.0,
         2.5,
         {"slices 1 to 6 are 2.5 mm apart, slices 6 to 10 5 mm apart (starting 12.5 mm from slice 1), slices 10 to "
          "15 2.5 mm apart (starting 32.5 mm from slice 1)"}},
        {"once, with 18.5 degrees of gantry tilt", geHead, 18.5, 4.0, {geChange, "sheared by 18.5 degrees"}},
        {"4 then 5 mm, the last slice three quarters of a plane past the grid's last",
         repeated({{4, 4.0}, {3, 5.0}}),
         0.0,
         4.0,
         {"slices 1 to 5 are 4 mm apart, slices 5 to 8 5 mm apart (starting 16 mm from slice 1)"}},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.what);
        TempDir dir;
        const testing::SliceSeries series = headSeries(c.stepsMm, c.tiltDegrees);
        testing::writeSliceSeries(dir / "series", series);
        auto imported = importPath(dir / "series");
        ASSERT_TRUE(imported.ok()) << imported.error().message;
        const Volume& v = imported->volume;
        EXPECT_TRUE(imported->info.resampled);
        ASSERT_EQ(imported->info.warnings.size(), c.warnings.size());
        for (std::size_t w = 0; w < c.warnings.size(); ++w)
            EXPECT_TRUE(mentions(imported->info.warnings[w], c.warnings[w])) << imported->info.warnings[w];
        EXPECT_NEAR(v.spacingMm().z, c.finestMm, 1e-6);
        double lengthMm = 0.0;
        for (const double step : c.stepsMm) lengthMm += step;
        EXPECT_EQ(v.dimensions().z, static_cast<int>(std::floor(lengthMm / c.finestMm + 0.01)) + 1);
        // The first slice's position is on plane 0.
        const glm::dvec3 first(glm::inverse(v.geometry().voxelToLps) * glm::dvec4(series.positions.front(), 1.0));
        EXPECT_NEAR(first.z, 0.0, 1e-6);
        expectVoxelsInterpolateTheBracketingSlices(v, series);
    }
}

TEST(DicomImportTest, ASliceMissingFromARunOfEvenSpacingIsRefusedWithWhereItBelongs) {
    TempDir dir;
    testing::SliceSeries series = headSeries(repeated({{15, 4.0}}), 0.0);
    series.positions.erase(series.positions.begin() + 6);  // z = 54 mm
    series.thicknessMm.pop_back();
    testing::writeSliceSeries(dir / "series", series);
    auto imported = importPath(dir / "series");
    ASSERT_FALSE(imported.ok());
    const std::string& message = imported.error().message;
    EXPECT_TRUE(mentions(message, "Slice 7 (")) << message;
    EXPECT_TRUE(mentions(message, "IM7")) << message;
    EXPECT_TRUE(mentions(message, "is 8 mm from slice 6 (")) << message;
    EXPECT_TRUE(mentions(message, "the series spacing is 4 mm there, so a slice is missing at -8 \\ -12 \\ 54 mm "
                                  "(Image Position (Patient) (0020,0032)), 24 mm along the stack from slice 1."))
        << message;
}

TEST(DicomImportTest, ACopyInASeriesWhoseSpacingChangesIsIgnoredButAnotherImageInItsPlaceIsRefused) {
    TempDir dir;
    testing::writeSliceSeries(dir / "series", headSeries(repeated({{13, 4.0}, {1, 1.08}, {13, 7.0}}), 0.0));
    std::filesystem::copy_file(dir / "series" / "IM20", dir / "series" / "copy-of-IM20");
    auto withCopy = importPath(dir / "series");
    ASSERT_TRUE(withCopy.ok()) << withCopy.error().message;
    EXPECT_TRUE(withCopy->info.resampled);
    EXPECT_EQ(withCopy->volume.dimensions().z, 37);
    const auto& warnings = withCopy->info.warnings;
    EXPECT_TRUE(std::any_of(warnings.begin(), warnings.end(), [](const std::string& w) {
        return mentions(w, "copy-of-IM20") && mentions(w, "the copy was ignored");
    }));
    EXPECT_TRUE(std::any_of(warnings.begin(), warnings.end(),
                            [](const std::string& w) { return mentions(w, "The slice spacing changes"); }));

    testing::editDicom(dir / "series" / "copy-of-IM20", DCM_SOPInstanceUID, "1.2.826.0.1.3680043.10.1234.99");
    auto clash = importPath(dir / "series");
    ASSERT_FALSE(clash.ok());
    EXPECT_TRUE(mentions(clash.error().message, "two different slices in one place")) << clash.error().message;
    EXPECT_TRUE(mentions(clash.error().message, "copy-of-IM20")) << clash.error().message;
}

TEST_F(BrokenSeriesTest, MixedSizesAndOrientationsAreRefused) {
    testing::editDicom(slice(4), DCM_ImageOrientationPatient, "1\\0\\0\\0\\0.8\\-0.6");
    auto tilted = importPath(series());
    ASSERT_FALSE(tilted.ok());
    EXPECT_TRUE(mentions(tilted.error().message, "oriented differently")) << tilted.error().message;
    EXPECT_TRUE(mentions(tilted.error().message, "IM4"));

    std::filesystem::remove(slice(4));
    CtaPhantomParams p = ctaPhantomParams(CtaPhantomSize::Tiny);
    p.dimensions = {16, 16, 12};
    p.extentMm = {230.0, 230.0, 60.0};
    auto other = makeCtaPhantom(p);
    ASSERT_TRUE(other.ok());
    ASSERT_TRUE(writeDicomSeries(dir_ / "other", other->volume, info_).ok());
    std::filesystem::copy_file(dir_ / "other" / "IM4", slice(4));
    auto mixed = importPath(series());
    ASSERT_FALSE(mixed.ok());
    EXPECT_TRUE(mentions(mixed.error().message, "16 x 16 pixels")) << mixed.error().message;
    EXPECT_TRUE(mentions(mixed.error().message, "one size"));
}

TEST_F(BrokenSeriesTest, ASeriesOverTheMemoryCapIsRefusedBeforeLoading) {
    auto scan = scanDicom(series());
    ASSERT_TRUE(scan.ok());
    ImportLimits limits;
    limits.maxBytes = 10000;  // the series needs 32 x 32 x 12 x 2 = 24576 bytes
    auto imported = importDicomSeries(scan->series.front(), limits);
    ASSERT_FALSE(imported.ok());
    EXPECT_TRUE(mentions(imported.error().message, "import limit")) << imported.error().message;
}

TEST_F(BrokenSeriesTest, TwoSeriesAreListedAndTheChoiceIsHonoured) {
    CaseInfo second = info_;
    second.seriesUid = "1.2.826.0.1.3680043.10.1234.2";
    second.seriesNumber = 2;
    second.seriesDescription = "second";
    ASSERT_TRUE(writeDicomSeries(series() / "more", *volume_, second).ok());
    auto scan = scanDicom(series());
    ASSERT_TRUE(scan.ok());
    ASSERT_EQ(scan->series.size(), 2u);
    EXPECT_TRUE(mentions(describeSeries(*scan), "second"));
    std::vector<std::string> notes;
    auto tie = chooseSeries(*scan, std::nullopt, notes);
    ASSERT_FALSE(tie.ok());
    EXPECT_TRUE(mentions(tie.error().message, "no single largest")) << tie.error().message;
    auto byNumber = chooseSeries(*scan, std::string("2"), notes);
    ASSERT_TRUE(byNumber.ok());
    EXPECT_EQ(byNumber.value()->uid, second.seriesUid);
    auto byUid = chooseSeries(*scan, info_.seriesUid, notes);
    ASSERT_TRUE(byUid.ok());
    EXPECT_EQ(byUid.value()->number, 1);
    auto missing = chooseSeries(*scan, std::string("7"), notes);
    ASSERT_FALSE(missing.ok());
    EXPECT_TRUE(mentions(missing.error().message, "no series '7'"));

    // One slice fewer in series 2: series 1 is the largest and is taken.
    std::filesystem::remove(series() / "more" / "IM12");
    scan = scanDicom(series());
    ASSERT_TRUE(scan.ok());
    auto largest = chooseSeries(*scan, std::nullopt, notes);
    ASSERT_TRUE(largest.ok());
    EXPECT_EQ(largest.value()->number, 1);
    EXPECT_TRUE(mentions(notes.back(), "largest CT series")) << notes.back();
}

}  // namespace
}  // namespace volfocus::io
