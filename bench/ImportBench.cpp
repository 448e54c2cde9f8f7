// Import and load speed of cases (issue 3): DICOM series to a Volume for the
// 54-slice tilted head phantom of ../shared/data and for the full-size CTA
// phantom exported as DICOM, and opening the full phantom's case folder
// (copy into sealed memory + checksum + Volume) against a plain read of its volume.raw measured
// in the same run. Medians; prints markdown.
//
//   volfocus-bench-import [SHARED_DATA_DIR]

#include "core/CommandLine.h"
#include "core/CtaPhantom.h"
#include "io/CaseFile.h"
#include "io/CaseLibrary.h"
#include "io/DicomExport.h"
#include "io/DicomImport.h"
#include "io/DicomScan.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <unistd.h>
#include <vector>

using namespace volfocus;
using io::CaseInfo, io::chooseSeries, io::importDicomSeries, io::loadCase, io::scanDicom, io::writeCase,
    io::writeDicomSeries;
namespace fs = std::filesystem;

namespace {

double medianMs(int runs, const std::function<void()>& work) {
    std::vector<double> ms;
    for (int r = 0; r < runs; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        work();
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(ms.begin(), ms.end());
    return ms[ms.size() / 2];
}

// Scan, choose and import one series; returns its slice count.
int importSeries(const fs::path& source) {
    auto scan = scanDicom(source);
    if (!scan) fail(scan.error().message);
    std::vector<std::string> notes;
    auto series = chooseSeries(*scan, std::nullopt, notes);
    if (!series) fail(series.error().message);
    auto imported = importDicomSeries(**series);
    if (!imported) fail(imported.error().message);
    return static_cast<int>((*series)->frames.size());
}

void importRow(const char* name, const fs::path& source, int runs) {
    int slices = 0;
    const double ms = medianMs(runs, [&] { slices = importSeries(source); });
    std::printf("| import %s | %d slices | %.0f ms | %.0f slices/s | >= 100 slices/s |\n", name, slices, ms,
                slices / (ms / 1000.0));
}

}  // namespace

int main(int argc, char** argv) {
    reportFailuresAs("volfocus-bench-import");
    const fs::path shared = argc > 1 ? fs::path(argv[1]) : fs::path(VOLFOCUS_SHARED_DATA_DIR);
    const fs::path work = fs::temp_directory_path() / ("volfocus-bench-import-" + std::to_string(::getpid()));
    fs::create_directories(work);

    std::printf("| what | size | median | rate or ratio | target |\n|---|---|---:|---:|---|\n");
    importRow("phantom-tilt (DICOM, tilted, resampled)", shared / "dicom" / "phantom-tilt", 5);

    auto phantom = makeCtaPhantom(ctaPhantomParams(CtaPhantomSize::Full));
    if (!phantom) fail(phantom.error().message);
    CaseInfo info;
    info.patientName = "PHANTOM^CTA";
    info.patientId = "VF-BENCH";
    info.modality = "CT";
    info.sourceKind = "phantom";
    if (auto w = writeDicomSeries(work / "dicom", phantom->volume, info); !w) fail(w.error().message);
    importRow("full CTA phantom (DICOM, 512 x 512 x 183)", work / "dicom", 3);

    const fs::path caseDir = work / "case";
    if (auto w = writeCase(caseDir, phantom->volume, info); !w) fail(w.error().message);
    const double plainMs = medianMs(7, [&] {
        std::ifstream in(caseDir / "volume.raw", std::ios::binary);
        std::vector<char> bytes(fs::file_size(caseDir / "volume.raw"));
        in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    });
    const double loadMs = medianMs(7, [&] {
        auto loaded = loadCase(caseDir);
        if (!loaded) fail(loaded.error().message);
    });
    const double mb = static_cast<double>(fs::file_size(caseDir / "volume.raw")) / 1e6;
    std::printf("| plain read of volume.raw (baseline) | %.0f MB | %.0f ms | 1.00 | |\n", mb, plainMs);
    std::printf("| open case (copy into sealed memory, checksum, Volume) | %.0f MB | %.0f ms | %.2f | < 150 ms |\n", mb,
                loadMs, loadMs / plainMs);
    fs::remove_all(work);
    return 0;
}
