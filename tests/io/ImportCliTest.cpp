// The real volfocus-import binary, run as a radiographer would run it.

#include "DicomTestSupport.h"
#include "core/AtomicFile.h"
#include "io/Checksum.h"
#include "io/Json.h"
#include "io/PngImage.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

namespace volfocus::io {
namespace {

namespace fs = std::filesystem;
using testing::dicomData;
using testing::runImport;
using testing::TempDir;

bool mentions(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// Nothing of a case named `name` is left in `parent`: no folder, no
// temporary folder beside it.
void expectNoCaseLeft(const fs::path& parent, const std::string& name) {
    EXPECT_FALSE(fs::exists(parent / name));
    for (const auto& entry : fs::directory_iterator(parent)) {
        EXPECT_FALSE(mentions(entry.path().filename().string(), name + ".tmp")) << entry.path();
    }
}

Json readJson(const fs::path& path) {
    auto text = readFile(path, 1 << 20);
    EXPECT_TRUE(text.ok());
    auto json = parseJson(text.ok() ? text.value() : "", path.string());
    EXPECT_TRUE(json.ok()) << (json.ok() ? "" : json.error().message);
    return json.ok() ? json.value() : Json();
}

TEST(ImportCliTest, BadInputsGiveAClearMessageExitCode65AndNoCase) {
    struct Row {
        const char* what;
        std::function<fs::path(const fs::path&)> makeSource;  // in a scratch folder
        const char* mentions;
        const char* names;  // the file the message must name
    };
    const auto copyFromTs = [](const fs::path& dir, const std::string& name) {
        fs::copy_file(dicomData("ts/1.dcm"), dir / name);
        return dir / name;
    };
    const Row rows[] = {
        {"empty file",
         [](const fs::path& d) {
             std::ofstream(d / "empty.dcm");
             return d / "empty.dcm";
         },
         "the file is empty", "empty.dcm"},
        {"truncated file",
         [](const fs::path& d) {
             auto text = readFile(dicomData("ts/1.dcm"), 1 << 20);
             std::ofstream(d / "cut.dcm", std::ios::binary) << text->substr(0, 200000);
             return d / "cut.dcm";
         },
         "truncated or damaged", "cut.dcm"},
        {"not DICOM but named .dcm",
         [](const fs::path& d) {
             std::ofstream(d / "notes.dcm") << "Patient seen on Monday.\n";
             return d / "notes.dcm";
         },
         "not a DICOM file", "notes.dcm"},
        {"DICOM without pixel data",
         [&](const fs::path& d) {
             const fs::path f = copyFromTs(d, "nopixels.dcm");
             DcmFileFormat ff;
             EXPECT_TRUE(ff.loadFile(f.string().c_str()).good());
             delete ff.getDataset()->remove(DCM_PixelData);
             EXPECT_TRUE(ff.saveFile(f.string().c_str(), EXS_LittleEndianExplicit).good());
             return f;
         },
         "without pixel data", "nopixels.dcm"},
        {"huge declared size",
         [&](const fs::path& d) {
             const fs::path f = copyFromTs(d, "huge.dcm");
             testing::editDicomUint16(f, DCM_Rows, 60000);
             testing::editDicomUint16(f, DCM_Columns, 60000);
             return f;
         },
         "declares 60000 x 60000 pixels", "huge.dcm"},
        {"folder without images",
         [](const fs::path& d) {
             fs::create_directory(d / "docs");
             std::ofstream(d / "docs" / "README.txt") << "no images here\n";
             return d / "docs";
         },
         "No DICOM images were found", "README.txt"},
        {"two series of equal size",
         [&](const fs::path& d) {
             fs::create_directories(d / "two" / "a");
             fs::create_directories(d / "two" / "b");
             copyFromTs(d / "two" / "a", "x.dcm");
             const fs::path other = copyFromTs(d / "two" / "b", "y.dcm");
             testing::editDicom(other, DCM_SeriesInstanceUID, "1.2.826.0.1.3680043.10.1234.77");
             return d / "two";
         },
         "no single largest one", "1.2.826.0.1.3680043.10.1234.77"},
        {"JPEG 2000 Part 2 multi-component",
         [](const fs::path& d) {
             testing::relabelTransferSyntax(dicomData("ts/9.dcm"), d / "part2.dcm", "1.2.840.10008.1.2.4.92");
             return d / "part2.dcm";
         },
         "unsupported transfer syntax", "part2.dcm"},
    };
    for (const Row& row : rows) {
        SCOPED_TRACE(row.what);
        TempDir dir;
        const fs::path source = row.makeSource(dir.path());
        const auto result = runImport({source.string(), (dir / "case").string()}, dir);
        EXPECT_EQ(result.exitCode, 65) << result.err;
        EXPECT_TRUE(mentions(result.err, row.mentions)) << result.err;
        EXPECT_TRUE(mentions(result.err, row.names)) << result.err;
        expectNoCaseLeft(dir.path(), "case");
    }
}

TEST(ImportCliTest, AMemoryCapRefusesTheSeriesBeforeLoadingIt) {
    TempDir dir;
    const auto result =
        runImport({"--max-memory-mb", "16", dicomData("phantom-tilt").string(), (dir / "case").string()}, dir);
    EXPECT_EQ(result.exitCode, 65);
    EXPECT_TRUE(mentions(result.err, "the import limit is 16 MB")) << result.err;
    expectNoCaseLeft(dir.path(), "case");
}

TEST(ImportCliTest, ACaseThatCannotBeWrittenExits73AndAnExistingCaseIsKept) {
    TempDir dir;
    std::ofstream(dir / "plainfile") << "x";
    const std::string src = dicomData("ts/1.dcm").string();
    auto underFile = runImport({src, (dir / "plainfile" / "case").string()}, dir);
    EXPECT_EQ(underFile.exitCode, 73);
    EXPECT_TRUE(mentions(underFile.err, "plainfile")) << underFile.err;
    auto nowhere = runImport({src, (dir / "no" / "such" / "case").string()}, dir);
    EXPECT_EQ(nowhere.exitCode, 73);
    EXPECT_TRUE(mentions(nowhere.err, "does not exist")) << nowhere.err;

    ASSERT_EQ(runImport({src, (dir / "case").string()}, dir).exitCode, 0);
    const std::string before = readFile(dir / "case" / "case.json", 1 << 20).value();
    auto again = runImport({dicomData("ts/4.dcm").string(), (dir / "case").string()}, dir);
    EXPECT_EQ(again.exitCode, 73);
    EXPECT_TRUE(mentions(again.err, "already exists")) << again.err;
    EXPECT_EQ(readFile(dir / "case" / "case.json", 1 << 20).value(), before);
    auto forced = runImport({"--force", dicomData("ts/4.dcm").string(), (dir / "case").string()}, dir);
    EXPECT_EQ(forced.exitCode, 0) << forced.err;
    EXPECT_NE(readFile(dir / "case" / "case.json", 1 << 20).value(), before);
    int entries = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir.path())) ++entries;
    EXPECT_EQ(entries, 3);  // plainfile, case, stderr.txt: no old or temporary folders
}

// A mistyped destination must not cost a whole scan of a CD first: the
// tilted phantom's folder would print notes for the files it skips.
TEST(ImportCliTest, AnUnwritableDestinationIsRefusedBeforeTheSourceIsRead) {
    TempDir dir;
    const auto result = runImport({dicomData("phantom-tilt").string(), (dir / "no" / "case").string()}, dir);
    EXPECT_EQ(result.exitCode, 73);
    EXPECT_TRUE(mentions(result.err, "does not exist")) << result.err;
    EXPECT_FALSE(mentions(result.err, "note:")) << result.err;
    const auto phantom = runImport({"--phantom", "tiny", (dir / "no" / "case").string()}, dir);
    EXPECT_EQ(phantom.exitCode, 73);
    EXPECT_TRUE(mentions(phantom.err, "does not exist")) << phantom.err;
}

TEST(ImportCliTest, UsageErrorsAndAMissingSourceHaveTheirOwnExitCodes) {
    TempDir dir;
    const auto bogus = runImport({"--bogus"}, dir);
    EXPECT_EQ(bogus.exitCode, 64);
    EXPECT_TRUE(mentions(bogus.err, "volfocus-import: unknown option \"--bogus\".\nusage: volfocus-import"))
        << bogus.err;
    const auto seed = runImport({"--phantom", "tiny", "--seed", "many", (dir / "c").string()}, dir);
    EXPECT_EQ(seed.exitCode, 64);
    EXPECT_TRUE(mentions(seed.err, "--seed needs a whole number of at least 0, not \"many\".")) << seed.err;
    EXPECT_EQ(runImport({"--series"}, dir).exitCode, 64);
    EXPECT_EQ(runImport({"only-one-argument"}, dir).exitCode, 64);
    EXPECT_EQ(runImport({"--phantom", "enormous", (dir / "c").string()}, dir).exitCode, 64);
    const auto missing = runImport({(dir / "nothing-here").string(), (dir / "case").string()}, dir);
    EXPECT_EQ(missing.exitCode, 66);
    EXPECT_TRUE(mentions(missing.err, "nothing-here"));
    EXPECT_EQ(runImport({"--help"}, dir).exitCode, 0);
}

TEST(ImportCliTest, JsonSummaryAndCaseJsonCarryTheKeysOtherToolsRelyOn) {
    TempDir dir;
    const auto result = runImport({"--json", dicomData("phantom-tilt").string(), (dir / "tilt").string()}, dir);
    ASSERT_EQ(result.exitCode, 0) << result.err;
    EXPECT_TRUE(mentions(result.err, "DIRFILE")) << result.err;  // the skipped file is noted
    auto parsed = parseJson(result.out, "stdout");
    ASSERT_TRUE(parsed.ok()) << parsed.error().message;
    const Json& s = parsed.value();
    const auto numbers = [](const Json* j) {
        std::vector<double> out;
        if (j && j->isArray())
            for (const Json& v : j->asArray()) out.push_back(v.isNumber() ? v.asNumber() : std::nan(""));
        return out;
    };
    EXPECT_EQ(numbers(s.find("dimensions")), (std::vector<double>{512, 600, 54}));
    const auto spacing = numbers(s.find("spacing_mm"));
    ASSERT_EQ(spacing.size(), 3u);
    EXPECT_DOUBLE_EQ(spacing[0], 0.482421875);
    ASSERT_TRUE(s.find("voxel_to_lps") && s.find("voxel_to_lps")->isArray());
    const auto& rows = s.find("voxel_to_lps")->asArray();
    ASSERT_EQ(rows.size(), 4u);
    EXPECT_EQ(numbers(&rows[3]), (std::vector<double>{0, 0, 0, 1}));
    EXPECT_DOUBLE_EQ(numbers(&rows[0])[3], -123.5);  // x of the first slice's position
    EXPECT_EQ(numbers(s.find("hu_range")).size(), 2u);
    EXPECT_EQ(s.find("patient")->find("name")->asString(), "HEAD");
    EXPECT_EQ(s.find("patient")->find("id")->asString(), "PLASTIC");
    EXPECT_EQ(s.find("series")->find("uid")->asString(), "1.3.46.670589.33.1.7303547162003802183.31761132431540865648");
    EXPECT_EQ(s.find("series")->find("description")->asString(), "STEREOTAXIS");
    EXPECT_EQ(s.find("series")->find("modality")->asString(), "CT");
    EXPECT_TRUE(s.find("resampled")->asBool());
    // The body mask hides the head holder and the air around it: most of
    // the 512 x 600 x 54 voxels, never the head (tests/io/BodyMaskDicomTest).
    ASSERT_TRUE(s.find("outside_body_voxels") && s.find("outside_body_voxels")->isNumber());
    EXPECT_GT(s.find("outside_body_voxels")->asNumber(), 0.5 * 512 * 600 * 54);
    EXPECT_LT(s.find("outside_body_voxels")->asNumber(), 0.9 * 512 * 600 * 54);
    ASSERT_TRUE(s.find("preset") && s.find("preset")->isString());
    EXPECT_EQ(s.find("preset")->asString(), "ct-angio") << "a CT in HU";
    ASSERT_TRUE(s.find("warnings")->isArray());
    EXPECT_FALSE(s.find("warnings")->asArray().empty());

    // case.json is the same document; volume.raw matches its size and checksum.
    Json onDisk = readJson(dir / "tilt" / "case.json");
    Json withoutDir = s;
    withoutDir.asObject().erase("case_dir");
    EXPECT_EQ(onDisk.dump(), withoutDir.dump());
    auto raw = readFile(dir / "tilt" / "volume.raw", std::size_t{1} << 30);
    ASSERT_TRUE(raw.ok());
    EXPECT_EQ(static_cast<double>(raw->size()), onDisk.find("volume")->find("bytes")->asNumber());
    EXPECT_EQ(raw->size(), std::size_t{512} * 600 * 54 * 2);
    EXPECT_EQ(volumeChecksum(std::as_bytes(std::span(raw->data(), raw->size()))),
              onDisk.find("volume")->find("checksum")->asString());
    auto thumb = readPng(dir / "tilt" / "thumbnail.png");
    ASSERT_TRUE(thumb.ok()) << thumb.error().message;
    EXPECT_EQ(std::max(thumb->width, thumb->height), 128);
}

// The GE head protocol of issue 15: 14 slices 4 mm apart over the
// posterior fossa, a 1.08 mm step, 14 slices 7 mm apart over the cerebrum.
TEST(ImportCliTest, ASeriesWhoseSpacingChangesImportsResampledWithTheWarning) {
    TempDir dir;
    testing::SliceSeries series;
    double z = 10.0;
    for (int k = 0; k < 28; ++k) {
        series.positions.push_back({-8.0, -12.0, z});
        series.thicknessMm.push_back(k < 14 ? 4.0 : 7.0);
        z += k < 13 ? 4.0 : k == 13 ? 1.08 : 7.0;
    }
    series.hu = [](int k, int i, int j) { return 40 * k + i + j; };
    testing::writeSliceSeries(dir / "ge-head", series);
    const auto result = runImport({"--json", (dir / "ge-head").string(), (dir / "case").string()}, dir);
    ASSERT_EQ(result.exitCode, 0) << result.err;
    const char* warning = "The slice spacing changes: slices 1 to 14 are 4 mm apart, slices 15 to 28 7 mm apart "
                          "(starting 53.08 mm from slice 1); the slices were resampled onto a regular grid 4 mm "
                          "apart, the finest of them.";
    EXPECT_TRUE(mentions(result.err, std::string("warning: ") + warning)) << result.err;
    auto summary = parseJson(result.out, "stdout");
    ASSERT_TRUE(summary.ok()) << summary.error().message;
    EXPECT_TRUE(summary->find("resampled")->asBool());
    EXPECT_EQ(summary->find("dimensions")->dump(), "[16, 24, 37]\n");
    EXPECT_EQ(summary->find("spacing_mm")->asArray()[2].asNumber(), 4.0);
    ASSERT_TRUE(summary->find("warnings")->isArray());
    const auto& warnings = summary->find("warnings")->asArray();
    EXPECT_TRUE(std::any_of(warnings.begin(), warnings.end(),
                            [&](const Json& w) { return w.isString() && w.asString() == warning; }));
    // case.json, which the kiosk and volfocus-cases read, says the same.
    const Json onDisk = readJson(dir / "case" / "case.json");
    EXPECT_TRUE(onDisk.find("resampled")->asBool());
    EXPECT_EQ(onDisk.find("warnings")->dump(), summary->find("warnings")->dump());
}

TEST(ImportCliTest, ListPrintsEachSeries) {
    TempDir dir;
    const auto result = runImport({"--list", dicomData("phantom-tilt").string()}, dir);
    ASSERT_EQ(result.exitCode, 0) << result.err;
    EXPECT_TRUE(mentions(result.out, "201\tCT\tSTEREOTAXIS\t54 slices\t512 x 512")) << result.out;
}

TEST(ImportCliTest, PhantomCasesCarryTheAneurysmAndRoundTripThroughDicom) {
    TempDir dir;
    ASSERT_EQ(runImport({"--phantom", "tiny", (dir / "direct").string()}, dir).exitCode, 0);
    const Json direct = readJson(dir / "direct" / "case.json");
    ASSERT_NE(direct.find("aneurysm"), nullptr);
    EXPECT_EQ(direct.find("aneurysm")->find("centre_voxel")->asArray().size(), 3u);
    ASSERT_NE(direct.find("default_focus"), nullptr);
    EXPECT_EQ(direct.find("source")->find("kind")->asString(), "phantom");
    // CT: the air around the head is outside the body, and only air.
    EXPECT_GT(direct.find("outside_body_voxels")->asNumber(), 0.0);

    const auto exported = runImport({"--phantom", "tiny", "--export-dicom", (dir / "dicom").string()}, dir);
    ASSERT_EQ(exported.exitCode, 0) << exported.err;
    const auto imported = runImport({(dir / "dicom").string(), (dir / "viaDicom").string()}, dir);
    ASSERT_EQ(imported.exitCode, 0) << imported.err;
    const Json via = readJson(dir / "viaDicom" / "case.json");
    EXPECT_EQ(via.find("volume")->find("checksum")->asString(), direct.find("volume")->find("checksum")->asString());
    // Decimal Strings (VR DS) hold at most 16 characters: the geometry
    // survives to 10 significant digits.
    for (std::size_t r = 0; r < 4; ++r)
        for (std::size_t c = 0; c < 4; ++c)
            EXPECT_NEAR(via.find("voxel_to_lps")->asArray()[r].asArray()[c].asNumber(),
                        direct.find("voxel_to_lps")->asArray()[r].asArray()[c].asNumber(), 1e-7);
    EXPECT_FALSE(via.find("resampled")->asBool());
}

TEST(ImportCliTest, AThesisVolFileBecomesACaseWithTheGivenSpacing) {
    TempDir dir;
    std::string raw;
    for (int i = 0; i < 4 * 3 * 2; ++i) {
        raw += static_cast<char>(i * 10);
        raw += '\0';
    }
    std::ofstream(dir / "head.raw", std::ios::binary) << raw;
    std::ofstream(dir / "head.vol") << "\\raw 0 4 3 2 1 2 0\nhead.raw\n";
    const auto result =
        runImport({"--json", "--spacing", "0.5,0.5,2", (dir / "head.vol").string(), (dir / "case").string()}, dir);
    ASSERT_EQ(result.exitCode, 0) << result.err;
    auto summary = parseJson(result.out, "stdout");
    ASSERT_TRUE(summary.ok());
    EXPECT_EQ(summary->find("dimensions")->dump(), "[4, 3, 2]\n");
    EXPECT_EQ(summary->find("spacing_mm")->dump(), "[0.5, 0.5, 2]\n");
    EXPECT_EQ(summary->find("hu_range")->dump(), "[0, 230]\n");
    EXPECT_EQ(summary->find("source")->find("kind")->asString(), "vol");
    EXPECT_EQ(summary->find("outside_body_voxels")->asNumber(), 0.0);  // not known to be CT: no mask
    EXPECT_EQ(summary->find("preset")->asString(), "angio-8bit") << "0-255 values";

    const auto badSpacing = runImport({"--spacing", "0.5,0", (dir / "head.vol").string(), (dir / "c2").string()}, dir);
    EXPECT_EQ(badSpacing.exitCode, 64);
    EXPECT_TRUE(mentions(badSpacing.err, "--spacing takes three positive millimetre values")) << badSpacing.err;
    EXPECT_TRUE(mentions(badSpacing.err, "\"0.5,0\"")) << badSpacing.err;
    std::ofstream(dir / "broken.vol") << "\\raw 0 4 3 2 1 2 0\nhead.raw\n"
                                      << "";
    std::filesystem::resize_file(dir / "head.raw", 10);
    const auto truncated = runImport({(dir / "broken.vol").string(), (dir / "c3").string()}, dir);
    EXPECT_EQ(truncated.exitCode, 65);
    EXPECT_TRUE(mentions(truncated.err, "head.raw")) << truncated.err;
    expectNoCaseLeft(dir.path(), "c3");
}

TEST(ImportCliTest, ANumberedImageSetBecomesACase) {
    TempDir dir;
    for (int n = 0; n < 5; ++n) {
        Image image = Image::blank(8, 6, 1);
        for (auto& p : image.pixels) p = static_cast<std::uint8_t>(40 * n);
        ASSERT_TRUE(writePng(dir / ("img_00" + std::to_string(n) + ".png"), image).ok());
    }
    const auto result =
        runImport({"--json", "--spacing", "0.8,0.8,1.5", (dir / "img_002.png").string(), (dir / "case").string()}, dir);
    ASSERT_EQ(result.exitCode, 0) << result.err;
    auto summary = parseJson(result.out, "stdout");
    ASSERT_TRUE(summary.ok());
    EXPECT_EQ(summary->find("dimensions")->dump(), "[8, 6, 5]\n");
    EXPECT_EQ(summary->find("hu_range")->dump(), "[0, 160]\n");
    EXPECT_EQ(summary->find("source")->find("kind")->asString(), "image-set");
    EXPECT_EQ(summary->find("outside_body_voxels")->asNumber(), 0.0);
    EXPECT_EQ(summary->find("source")->find("files")->asNumber(), 5.0);
}

TEST(ImportCliTest, CasesToolListsTheLibraryAndFlagsABrokenCase) {
    TempDir lib;
    ASSERT_EQ(runImport({"--phantom", "tiny", (lib / "phantom").string()}, lib).exitCode, 0);
    ASSERT_EQ(runImport({dicomData("ts/1.dcm").string(), (lib / "slice").string()}, lib).exitCode, 0);
    const std::string list = testing::quoted(VOLFOCUS_CASES_EXE) + " --cases " + testing::quoted(lib.path().string());
    const auto run = [&](const std::string& extra) {
        testing::CommandResult r;
        FILE* pipe = ::popen((list + extra + " 2>/dev/null").c_str(), "r");
        char buf[4096];
        std::size_t n;
        while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) r.out.append(buf, n);
        const int status = ::pclose(pipe);
        r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        return r;
    };
    auto ok = run(" --verify");
    EXPECT_EQ(ok.exitCode, 0);
    EXPECT_TRUE(mentions(ok.out, "phantom\tPHANTOM^CTA")) << ok.out;
    EXPECT_TRUE(mentions(ok.out, "slice\t")) << ok.out;

    {
        std::fstream f(lib / "slice" / "volume.raw", std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(4);
        f.put('\x55');
    }
    EXPECT_EQ(run("").exitCode, 0);  // the quick listing checks sizes only
    auto verified = run(" --verify --json");
    EXPECT_EQ(verified.exitCode, 1);
    auto doc = parseJson(verified.out, "stdout");
    ASSERT_TRUE(doc.ok()) << verified.out;
    const auto& cases = doc->find("cases")->asArray();
    ASSERT_EQ(cases.size(), 2u);
    EXPECT_FALSE(cases[0].find("broken")->asBool());
    EXPECT_TRUE(cases[1].find("broken")->asBool());
    EXPECT_TRUE(mentions(cases[1].find("problem")->asString(), "checksum"));
}

}  // namespace
}  // namespace volfocus::io
