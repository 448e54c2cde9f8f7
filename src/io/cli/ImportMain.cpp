// volfocus-import: makes a case folder from what a hospital hands over.
//
//   volfocus-import [--series UID|NUMBER] [--json] [--force] SRC CASE_DIR
//   volfocus-import [--spacing SX,SY,SZ] VOLUME.vol CASE_DIR   (the thesis' format)
//   volfocus-import [--spacing SX,SY,SZ] IMAGE_000.png CASE_DIR  (a numbered set, 7.2.1)
//   volfocus-import --list SRC
//   volfocus-import --phantom tiny|small|full|noisy [--seed N] [--noise HU] CASE_DIR
//   volfocus-import --phantom tiny|small|full|noisy --export-dicom DIR
//
// SRC is a folder (searched recursively), a DICOMDIR or one DICOM file.
// Exit codes (sysexits.h): 0 done, 64 wrong command line, 65 bad input data,
// 66 SRC missing, 70 internal error, 73 the case cannot be written.

#include "core/CommandLine.h"
#include "core/CtaPhantom.h"
#include "core/Format.h"
#include "core/ParseNumber.h"
#include "io/CaseFile.h"
#include "io/DicomCaseImport.h"
#include "io/DicomExport.h"
#include "io/DicomScan.h"
#include "io/ImageSet.h"
#include "io/VolFile.h"

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

namespace {

using namespace volfocus;
using namespace volfocus::io;
namespace fs = std::filesystem;

enum Exit : int {
    kOk = 0,
    kUsage = kExitUsage,
    kDataError = 65,
    kNoInput = 66,
    kSoftware = 70,
    kCannotCreate = 73,
};

constexpr const char* kUsageText =
    "usage: volfocus-import [--series UID|NUMBER] [--json] [--force] [--max-memory-mb N] [--threads N] SRC CASE_DIR\n"
    "       volfocus-import [--spacing SX,SY,SZ] [--unsigned] VOLUME.vol CASE_DIR\n"
    "       volfocus-import [--spacing SX,SY,SZ] IMAGE_000.png|.jpg CASE_DIR   (a numbered image set)\n"
    "       volfocus-import --list SRC\n"
    "       volfocus-import --phantom tiny|small|full|noisy [--seed N] [--noise HU] [--json] [--force] CASE_DIR\n"
    "       volfocus-import --phantom tiny|small|full|noisy [--seed N] [--noise HU] --export-dicom DIR\n"
    "SRC: a folder of DICOM files (searched recursively), a DICOMDIR, or one DICOM file.\n"
    "--threads N: decode, resample and find the body mask on N threads (0, the default: every core).\n"
    "Exit codes: 0 done, 64 wrong command line, 65 bad input, 66 SRC missing, 70 internal error,\n"
    "73 the case cannot be written.\n";

struct Options {
    std::vector<std::string> positional;
    std::optional<std::string> series;
    std::optional<std::string> phantom;
    std::optional<std::string> exportDicom;
    std::uint64_t seed = 1;
    std::optional<double> noise;
    std::size_t maxMemoryMb = 4096;
    int threads = 0;
    std::optional<glm::dvec3> spacing;
    bool unsignedData = false;
    bool list = false;
    bool json = false;
    bool force = false;
    bool help = false;
};

int usage(const std::string& why) { return usageError("volfocus-import", why, kUsageText); }

// "0.5,0.5,1.25": the voxel spacing in millimetres, each positive.
std::optional<glm::dvec3> parseSpacing(const std::string& text) {
    glm::dvec3 spacing{0.0};
    std::size_t start = 0;
    for (int axis = 0; axis < 3; ++axis) {
        const std::size_t comma = text.find(',', start);
        if ((comma == std::string::npos) != (axis == 2)) return std::nullopt;
        const std::string part = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        const Result<double> millimetres = parseNumber(part);
        if (!millimetres || !(*millimetres > 0.0)) return std::nullopt;
        spacing[axis] = *millimetres;
        start = comma + 1;
    }
    return spacing;
}

Result<Options> parseOptions(CommandLine& line) {
    Options o;
    while (line.next()) {
        if (line.isHelp()) o.help = true;
        else if (line.is("--list")) o.list = true;
        else if (line.is("--json")) o.json = true;
        else if (line.is("--force")) o.force = true;
        else if (line.is("--unsigned")) o.unsignedData = true;
        else if (line.is("--series")) o.series = line.value();
        else if (line.is("--phantom")) o.phantom = line.value();
        else if (line.is("--export-dicom")) o.exportDicom = line.value();
        else if (line.is("--seed")) o.seed = static_cast<std::uint64_t>(line.integer(0));
        else if (line.is("--noise")) o.noise = line.number();
        else if (line.is("--max-memory-mb")) o.maxMemoryMb = static_cast<std::size_t>(line.integer(1));
        else if (line.is("--threads")) o.threads = static_cast<int>(line.integer(0, 1024));
        else if (line.is("--spacing")) {
            const std::string text = line.value();
            o.spacing = parseSpacing(text);
            if (!o.spacing) {
                line.reject(
                    format("--spacing takes three positive millimetre values, as 0.5,0.5,1.25; not \"{}\".", text));
            }
        } else if (line.isOption()) line.unknown();
        else o.positional.push_back(line.current());
    }
    if (!line.ok()) return line.error();
    return o;
}

// At most 20 lines, so a CD full of unrelated files does not bury the result.
void printNotes(const std::vector<std::string>& notes, const char* kind) {
    constexpr std::size_t kMax = 20;
    for (std::size_t i = 0; i < notes.size() && i < kMax; ++i) std::cerr << kind << ": " << notes[i] << "\n";
    if (notes.size() > kMax) std::cerr << kind << ": ... and " << notes.size() - kMax << " more.\n";
}

int writeAndReport(const fs::path& caseDir, const Volume& volume, const CaseInfo& given, const Options& o) {
    // The body mask is found while volume.raw goes to disk (and, on more
    // than one thread, while it is written); `info` is then what case.json
    // says.
    CaseInfo info = given;
    bool maskFailed = false;
    WriteCaseOptions options;
    options.replace = o.force;
    options.besideTheWrite = o.threads != 1;
    options.whileFlushing = [&](CaseInfo& writing) -> Result<void> {
        auto done = completeCaseInfo(volume, writing, o.threads);
        if (!done) {
            maskFailed = true;
            return done;
        }
        info = writing;
        return success();
    };
    auto written = writeCase(caseDir, volume, given, options);
    if (!written) {
        std::cerr << "volfocus-import: " << written.error().message << "\n";
        return maskFailed ? kSoftware : kCannotCreate;
    }
    printNotes(info.warnings, "warning");
    if (o.json) {
        Json summary = written.value();
        summary["case_dir"] = fs::absolute(caseDir).lexically_normal().string();
        std::cout << summary.dump();
    } else {
        const glm::ivec3 n = volume.dimensions();
        std::cerr << format("Wrote '{}': {} x {} x {} voxels, values {} to {}{}{}.\n", caseDir.string(), n.x, n.y, n.z,
                            volume.huRange().min, volume.huRange().max, info.modality == "CT" ? " HU" : "",
                            info.resampled ? ", resampled onto a regular grid" : "");
    }
    return kOk;
}

// Asked before any slow work, so that a mistyped CASE_DIR fails in a blink.
int checkDestination(const fs::path& caseDir, const Options& o) {
    auto destination = checkCaseDestination(caseDir, {o.force});
    if (destination) return kOk;
    std::cerr << "volfocus-import: " << destination.error().message << "\n";
    return kCannotCreate;
}

int runPhantom(const Options& o) {
    auto size = parseCtaPhantomSize(*o.phantom);
    if (!size) return usage(size.error().message);
    if (o.positional.size() != (o.exportDicom ? 0u : 1u)) {
        return usage(o.exportDicom ? "--export-dicom takes the folder; no other arguments."
                                   : "--phantom needs exactly one CASE_DIR.");
    }
    if (!o.exportDicom) {
        if (int bad = checkDestination(o.positional[0], o)) return bad;
    }
    CtaPhantomParams params = ctaPhantomParams(*size);
    params.seed = o.seed;
    if (o.noise) params.noiseHu = *o.noise;
    auto phantom = makeCtaPhantom(params);
    if (!phantom) return usage(phantom.error().message);
    CaseInfo info;
    info.patientName = "PHANTOM^CTA";
    info.patientId = format("VF-PHANTOM-{}-{}", *o.phantom, o.seed);
    info.studyDescription = "Synthetic CT angiography of the head";
    info.seriesDescription = format("CTA phantom ({}, seed {})", *o.phantom, o.seed);
    info.modality = "CT";
    info.seriesNumber = 1;
    info.windows = {{"VESSELS", 300.0, 800.0}, {"BONE", 600.0, 2800.0}, {"BRAIN", 40.0, 80.0}};
    info.sourceKind = "phantom";
    info.source = *o.phantom;
    info.aneurysmCentreVoxel = phantom->aneurysmCentreVoxel;
    info.aneurysmRadiusMm = phantom->aneurysmRadiusMm;
    info.defaultFocus = phantom->defaultFocus;
    if (o.exportDicom) {
        auto written = writeDicomSeries(*o.exportDicom, phantom->volume, info);
        if (!written) {
            std::cerr << "volfocus-import: " << written.error().message << "\n";
            return kCannotCreate;
        }
        std::cerr << format("Wrote {} DICOM slices into '{}'.\n", written.value(), *o.exportDicom);
        return kOk;
    }
    return writeAndReport(o.positional[0], phantom->volume, info, o);
}

int run(int argc, char** argv) {
    CommandLine line(argc, argv);
    Result<Options> parsed = parseOptions(line);
    if (!parsed) return usage(parsed.error().message);
    const Options& o = *parsed;
    if (o.help) {
        std::cout << kUsageText;
        return kOk;
    }
    if (o.phantom) return runPhantom(o);
    if (o.list ? o.positional.size() != 1 : o.positional.size() != 2) {
        return usage(o.list ? "--list needs exactly one SRC." : "give SRC and CASE_DIR.");
    }
    const fs::path source = o.positional[0];
    std::error_code ec;
    if (!fs::exists(source, ec)) {
        std::cerr << "volfocus-import: '" << source.string() << "' does not exist.\n";
        return kNoInput;
    }
    if (!o.list) {
        if (int bad = checkDestination(o.positional[1], o)) return bad;
    }
    if (!o.list && source.extension() == ".vol") {
        VolReadOptions options;
        options.spacingGiven = o.spacing.has_value();
        options.spacingMm = o.spacing.value_or(glm::dvec3(1.0));
        options.signed16 = !o.unsignedData;
        options.maxBytes = o.maxMemoryMb << 20;
        auto read = readVolFile(source, options);
        if (!read) {
            std::cerr << "volfocus-import: " << read.error().message << "\n";
            return kDataError;
        }
        CaseInfo info;
        info.seriesDescription = source.stem().string();
        info.sourceKind = "vol";
        info.source = fs::absolute(source).lexically_normal().string();
        info.sourceFiles = 2;
        info.warnings = read->warnings;
        return writeAndReport(o.positional[1], read->volume, info, o);
    }
    if (!o.list && isImageSetFile(source)) {
        ImageSetOptions options;
        options.spacingGiven = o.spacing.has_value();
        options.spacingMm = o.spacing.value_or(glm::dvec3(1.0));
        options.maxBytes = o.maxMemoryMb << 20;
        auto read = readImageSet(source, options);
        if (!read) {
            std::cerr << "volfocus-import: " << read.error().message << "\n";
            return kDataError;
        }
        CaseInfo info;
        info.seriesDescription = read->set.base + "*" + read->set.suffix;
        info.sourceKind = "image-set";
        info.source = fs::absolute(source).lexically_normal().string();
        info.sourceFiles = read->set.last - read->set.first + 1;
        info.warnings = read->warnings;
        return writeAndReport(o.positional[1], read->volume, info, o);
    }
    if (o.list) {
        auto scan = scanDicom(source);
        if (!scan) {
            std::cerr << "volfocus-import: " << scan.error().message << "\n";
            return kDataError;
        }
        printNotes(scan->notes, "note");
        std::cout << "number\tmodality\tdescription\tslices\tsize\tuid\n" << describeSeries(*scan);
        return scan->series.empty() ? kDataError : kOk;
    }
    DicomCaseRequest request;
    request.series = o.series;
    request.limits.maxBytes = o.maxMemoryMb << 20;
    request.limits.threads = o.threads;
    DicomCaseNotes notes;
    auto imported = importDicomCase(source, request, notes);
    // chooseSeries adds its notes only when it succeeds.
    printNotes(notes.skipped, "note");
    printNotes(notes.choice, "note");
    if (!imported) {
        std::cerr << "volfocus-import: " << imported.error().message << "\n";
        return kDataError;
    }
    return writeAndReport(o.positional[1], imported->volume, imported->info, o);
}

}  // namespace

int main(int argc, char** argv) {
    try {
        return run(argc, argv);
    } catch (const std::bad_alloc&) {
        std::cerr << "volfocus-import: out of memory.\n";
        return kSoftware;
    } catch (const std::exception& e) {
        std::cerr << "volfocus-import: internal error: " << e.what() << "\n";
        return kSoftware;
    }
}
