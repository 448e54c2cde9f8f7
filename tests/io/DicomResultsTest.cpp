// What goes back to the PACS (issue 27): the secondary capture of a view and
// the TID 1500 measurement report, written from the real phantom-tilt
// series (a scanner's) and checked by tools that are not DCMTK's writers:
// dicom3tools' dciodvfy for the IOD rules, DCMTK's dsrdump reading the SR
// back, and DCMTK's parser for the attributes.
#include "DicomTestSupport.h"
#include "core/BurnedInText.h"
#include "core/DomeNeckRatio.h"
#include "io/CaseFile.h"
#include "io/CaseLibrary.h"
#include "io/MeasurementReport.h"
#include "io/Outbox.h"
#include "io/SecondaryCapture.h"

#include "support/ChildProcess.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <regex>

namespace volfocus::io {
namespace {

namespace fs = std::filesystem;
using testing::dicomData;
using testing::importFolder;
using testing::TempDir;

const char* const kDciodvfy = "/usr/bin/dciodvfy";

// A picture with something in it: a gradient.
Image gradient(int width, int height) {
    Image picture = Image::blank(width, height, 4);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            std::uint8_t* p = picture.row(y) + x * 4;
            p[0] = static_cast<std::uint8_t>(x * 255 / width);
            p[1] = static_cast<std::uint8_t>(y * 255 / height);
            p[2] = 90;
            p[3] = 255;
        }
    return picture;
}

const CaseInfo& tiltInfo() {
    static const CaseInfo info = [] {
        auto imported = importFolder(dicomData("phantom-tilt"));
        EXPECT_TRUE(imported) << imported.error().message;
        return imported ? imported->info : CaseInfo{};
    }();
    return info;
}

std::string attribute(const fs::path& file, const DcmTagKey& tag) {
    DcmFileFormat f;
    if (f.loadFile(file.c_str()).bad()) return "(unreadable)";
    OFString value;
    f.getDataset()->findAndGetOFStringArray(tag, value);
    return value.c_str();
}

// dciodvfy's error lines ("Error - ..."); warnings are its opinions.
std::vector<std::string> dciodvfyErrors(const fs::path& file, std::string& all) {
    all = volfocus::testing::runCommand(std::string(kDciodvfy) + " '" + file.string() + "'").output;
    std::vector<std::string> errors;
    std::istringstream lines(all);
    for (std::string line; std::getline(lines, line);)
        if (line.rfind("Error", 0) == 0) errors.push_back(line);
    return errors;
}

TEST(DicomResultsTest, ImportKeepsWhatResultsNeedAndCaseJsonRoundTripsIt) {
    const CaseInfo& info = tiltInfo();
    EXPECT_FALSE(info.studyUid.empty());
    EXPECT_FALSE(info.frameOfReferenceUid.empty());
    EXPECT_EQ(info.sopClassUid, UID_CTImageStorage);
    EXPECT_EQ(info.sopInstanceUids.size(), 54u);
    auto imported = importFolder(dicomData("phantom-tilt"));
    ASSERT_TRUE(imported);
    TempDir temp;
    ASSERT_TRUE(writeCase(temp / "case", imported->volume, imported->info));
    auto loaded = loadCase(temp / "case");
    ASSERT_TRUE(loaded) << loaded.error().message;
    const CaseInfo& back = loaded->summary.info;
    EXPECT_EQ(back.frameOfReferenceUid, info.frameOfReferenceUid);
    EXPECT_EQ(back.sopInstanceUids, info.sopInstanceUids);
    EXPECT_EQ(back.sopClassUid, info.sopClassUid);
    EXPECT_EQ(back.patientSex, info.patientSex);
    EXPECT_EQ(back.patientBirthDate, info.patientBirthDate);
    EXPECT_EQ(back.accessionNumber, info.accessionNumber);
    EXPECT_EQ(back.characterSet, info.characterSet);
}

struct CaptureCase {
    const char* name;
    std::optional<std::string> distortion;
};
const CaptureCase kCaptures[] = {{"undistorted", std::nullopt}, {"fisheye", "fisheye"}};

TEST(DicomResultsTest, SecondaryCaptureIsValidAndInTheSourceStudy) {
    for (const CaptureCase& c : kCaptures) {
        SCOPED_TRACE(c.name);
        TempDir temp;
        const Image picture = gradient(321, 200);  // odd width: odd pixel data length
        auto written = writeSecondaryCapture(temp / "outbox", tiltInfo(), {picture, "3D view", c.distortion});
        ASSERT_TRUE(written) << written.error().message;
        EXPECT_EQ(written->file.parent_path(), temp / "outbox");
        EXPECT_TRUE(fs::is_directory(temp / "outbox" / kOutboxSent));
        std::string report;
        EXPECT_EQ(dciodvfyErrors(written->file, report), std::vector<std::string>{}) << report;
        EXPECT_EQ(attribute(written->file, DCM_SOPClassUID), UID_SecondaryCaptureImageStorage);
        EXPECT_EQ(attribute(written->file, DCM_StudyInstanceUID), tiltInfo().studyUid);
        EXPECT_EQ(attribute(written->file, DCM_PatientID), tiltInfo().patientId);
        EXPECT_NE(attribute(written->file, DCM_SeriesInstanceUID), tiltInfo().seriesUid);
        EXPECT_EQ(attribute(written->file, DCM_SeriesInstanceUID), written->seriesUid);
        EXPECT_EQ(attribute(written->file, DCM_SOPInstanceUID), written->sopInstanceUid);
        EXPECT_EQ(attribute(written->file, DCM_BurnedInAnnotation), "YES");
        EXPECT_EQ(attribute(written->file, DCM_PhotometricInterpretation), "RGB");
        EXPECT_EQ(attribute(written->file, DCM_SeriesDescription), "3D view");
        DcmFileFormat f;
        ASSERT_TRUE(f.loadFile(written->file.c_str()).good());
        DcmSequenceOfItems* sources = nullptr;
        ASSERT_TRUE(f.getDataset()->findAndGetSequence(DCM_SourceImageSequence, sources).good());
        EXPECT_EQ(sources->card(), 54u);
        const Uint8* pixels = nullptr;
        unsigned long count = 0;
        ASSERT_TRUE(f.getDataset()->findAndGetUint8Array(DCM_PixelData, pixels, &count).good());
        ASSERT_GE(count, 321u * 200u * 3u);
        // The picture's pixels where no text is; the text's where it is.
        int changed = 0;
        for (int y = 0; y < 200; ++y)
            for (int x = 0; x < 321; ++x)
                for (int ch = 0; ch < 3; ++ch) changed += pixels[(y * 321 + x) * 3 + ch] != picture.row(y)[x * 4 + ch];
        const std::string comments = attribute(written->file, DCM_ImageComments);
        if (c.distortion) {
            EXPECT_GT(changed, 300) << "the words are not burned in";
            EXPECT_NE(comments.find(kDistortedNotToScale), std::string::npos) << comments;
        } else {
            EXPECT_EQ(changed, 0);
            EXPECT_EQ(comments, "");
        }
    }
}

MeasurementReport tiltReport(bool distorted) {
    MeasurementReport r;
    const glm::dvec3 a{-12.25, 30.5, 101.75}, b{-4.125, 33.0, 99.5}, c{10.0, -20.0, 80.0}, d{13.5, -18.25, 80.0};
    r.lengths.push_back({"dome", a, b, {glm::length(b - a), 0.45}});
    r.lengths.push_back({"neck", c, d, {glm::length(d - c), 0.5}});
    // The height from the neck's centre to the dome's far wall.
    const glm::dvec3 centre = 0.5 * (c + d), wall{14.0, -9.5, 84.25};
    r.lengths.push_back({"height", centre, wall, {glm::length(wall - centre), 0.55}});
    r.lengths.push_back({"distance 1", a, d, {glm::length(d - a), 0.6}});
    auto ratio = domeNeckRatio(r.lengths[0].width, r.lengths[1].width);
    EXPECT_TRUE(ratio);
    if (ratio) r.domeNeck = *ratio;
    auto aspect = aspectRatio(r.lengths[2].width, r.lengths[1].width);
    EXPECT_TRUE(aspect);
    if (aspect) r.aspect = *aspect;
    if (distorted) r.distortion = "fisheye";
    return r;
}

TEST(DicomResultsTest, MeasurementReportIsValidAndReadsBackItsLengthsAndPoints) {
    for (const bool distorted : {false, true}) {
        SCOPED_TRACE(distorted ? "distorted" : "undistorted");
        TempDir temp;
        const MeasurementReport report = tiltReport(distorted);
        auto written = writeMeasurementReport(temp / "outbox", tiltInfo(), report);
        ASSERT_TRUE(written) << written.error().message;
        std::string all;
        EXPECT_EQ(dciodvfyErrors(written->file, all), std::vector<std::string>{}) << all;
        EXPECT_EQ(attribute(written->file, DCM_StudyInstanceUID), tiltInfo().studyUid);
        EXPECT_EQ(attribute(written->file, DCM_PatientName), tiltInfo().patientName);
        EXPECT_EQ(attribute(written->file, DCM_Modality), "SR");
        EXPECT_NE(attribute(written->file, DCM_SeriesInstanceUID), tiltInfo().seriesUid);

        const auto dump = volfocus::testing::runCommand("dsrdump +Pl +Pc '" + written->file.string() + "'");
        ASSERT_EQ(dump.exitCode, 0) << dump.output;
        EXPECT_NE(dump.output.find("Imaging Measurement Report"), std::string::npos) << dump.output;
        // Each length, in order, as "Length" = "VALUE" (UCUM:mm ...), then
        // its SCOORD3D polyline of two points in the source frame.
        const std::regex length(R"re(NUM:\(410668003,SCT,"Length"\)="([0-9.]+)" \(mm,UCUM)re");
        const std::string number = "([-0-9.e+]+)";
        const std::regex scoord("SCOORD3D:=\\(POLYLINE,([0-9.]*)," + number + "/" + number + "/" + number + "," +
                                number + "/" + number + "/" + number + "\\)");
        std::vector<double> lengths;
        for (std::sregex_iterator m(dump.output.begin(), dump.output.end(), length), end; m != end; ++m)
            lengths.push_back(std::stod((*m)[1]));
        ASSERT_EQ(lengths.size(), report.lengths.size()) << dump.output;
        std::vector<std::smatch> points;
        for (std::sregex_iterator m(dump.output.begin(), dump.output.end(), scoord), end; m != end; ++m)
            points.push_back(*m);
        ASSERT_EQ(points.size(), report.lengths.size()) << dump.output;
        for (std::size_t i = 0; i < lengths.size(); ++i) {
            const MeasuredLength& l = report.lengths[i];
            EXPECT_NEAR(lengths[i], l.width.mm, 0.01) << l.label;
            const glm::dvec3 from{std::stod(points[i][2]), std::stod(points[i][3]), std::stod(points[i][4])};
            const glm::dvec3 to{std::stod(points[i][5]), std::stod(points[i][6]), std::stod(points[i][7])};
            EXPECT_NEAR(glm::length(from - l.fromLps), 0.0, 0.001) << l.label;
            EXPECT_NEAR(glm::length(to - l.toLps), 0.0, 0.001) << l.label;
        }
        // Each SCOORD3D's Referenced Frame of Reference UID (3006,0024),
        // which dsrdump does not print: the source's.
        DcmFileFormat f;
        ASSERT_TRUE(f.loadFile(written->file.c_str()).good());
        std::vector<std::string> frames;
        DcmStack stack;
        while (f.getDataset()->search(DCM_ReferencedFrameOfReferenceUID, stack, ESM_afterStackTop, OFTrue).good()) {
            OFString uid;
            static_cast<DcmElement*>(stack.top())->getOFString(uid, 0);
            frames.push_back(uid.c_str());
        }
        EXPECT_EQ(frames, std::vector<std::string>(report.lengths.size(), tiltInfo().frameOfReferenceUid));
        EXPECT_EQ(dump.output.find("Measured through a distortion") != std::string::npos, distorted) << dump.output;
        std::string lower = dump.output;
        std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char ch) { return std::tolower(ch); });
        EXPECT_NE(lower.find(std::string("\"") + toString(report.domeNeck->neckClass) + "\""), std::string::npos);
        // The ratios with their ranges, as the kiosk shows them (to 0.001).
        auto ratioNamed = [&](const std::string& name) {
            std::smatch m;
            const std::regex named("NUM:\\([-A-Z]+,99VOLFOCUS,\"" + name + "\"\\)=\"([0-9.]+)\" \\(1,UCUM");
            return std::regex_search(dump.output, m, named) ? std::stod(m[1]) : -1.0;
        };
        EXPECT_NEAR(ratioNamed("Dome to neck ratio"), report.domeNeck->ratio, 0.001) << dump.output;
        EXPECT_NEAR(ratioNamed("Aneurysm aspect ratio, height to neck"), report.aspect->ratio, 0.001) << dump.output;
        EXPECT_NEAR(ratioNamed("Aneurysm aspect ratio, lowest"), report.aspect->lowestRatio, 0.001) << dump.output;
        EXPECT_NEAR(ratioNamed("Aneurysm aspect ratio, highest"), report.aspect->highestRatio, 0.001) << dump.output;
        EXPECT_NE(dump.output.find("\"Tracking Identifier\")=\"height/neck\""), std::string::npos) << dump.output;
    }
}

// A case with no study gets nothing written, and a sentence why.
TEST(DicomResultsTest, NothingIsWrittenForACaseWithoutAStudy) {
    struct NoStudy {
        const char* name;
        CaseInfo info;
    };
    CaseInfo phantom;
    phantom.sourceKind = "phantom";
    phantom.source = "small";
    CaseInfo vol;
    vol.sourceKind = "vol";
    vol.source = "/cases/head.vol";
    CaseInfo oldCase = tiltInfo();  // imported before the Frame of Reference was kept
    oldCase.frameOfReferenceUid.clear();
    const NoStudy cases[] = {{"phantom", phantom}, {"vol", vol}};
    for (const NoStudy& c : cases) {
        SCOPED_TRACE(c.name);
        TempDir temp;
        auto sc = writeSecondaryCapture(temp / "outbox", c.info, {gradient(16, 16), "3D view", std::nullopt});
        ASSERT_FALSE(sc);
        EXPECT_NE(sc.error().message.find("not from a DICOM study"), std::string::npos) << sc.error().message;
        auto sr = writeMeasurementReport(temp / "outbox", c.info, tiltReport(false));
        ASSERT_FALSE(sr);
        EXPECT_NE(sr.error().message.find("nothing is written"), std::string::npos) << sr.error().message;
        EXPECT_FALSE(fs::exists(temp / "outbox"));
    }
    TempDir temp;
    auto sr = writeMeasurementReport(temp / "outbox", oldCase, tiltReport(false));
    ASSERT_FALSE(sr);
    EXPECT_NE(sr.error().message.find("import the series again"), std::string::npos) << sr.error().message;
    EXPECT_FALSE(fs::exists(temp / "outbox"));
}

TEST(DicomResultsTest, BurnedInTextRefusesWhatItCannotDraw) {
    Image picture = Image::blank(200, 20, 3);
    EXPECT_TRUE(burnInText(picture, kDistortedNotToScale, 1, 1, 1));
    auto refused = burnInText(picture, "distorted", 1, 1, 1);
    ASSERT_FALSE(refused);
    EXPECT_NE(refused.error().message.find("'d'"), std::string::npos) << refused.error().message;
    Image grey = Image::blank(20, 20, 1);
    EXPECT_FALSE(burnInText(grey, "A", 0, 0, 1));
}

}  // namespace
}  // namespace volfocus::io
