// Import and load speed of cases (issue 3): DICOM series to a Volume for the
// 54-slice tilted head phantom of ../shared/data and for the full-size CTA
// phantom exported as DICOM, and opening the full phantom's case folder
// (copy into sealed memory + checksum + Volume) against a plain read of its volume.raw measured
// in the same run. Then (issue 28) the whole volfocus-import command on the
// full phantom's 183 slices, uncompressed and as JPEG 2000 lossless, on one
// thread and on every core, beside dcm2niix on the same files when it is
// installed, and (when eatmydata is installed) once more with its flushes
// made no-ops, the work dcm2niix does; then the import's stages timed in
// this process. Prints the load average at the start and the end. Medians;
// prints markdown.
//
//   volfocus-bench-import [SHARED_DATA_DIR]

#include "core/CommandLine.h"
#include "core/CtaPhantom.h"
#include "core/Format.h"
#include "core/ParallelFor.h"
#include "io/CaseFile.h"
#include "io/CaseLibrary.h"
#include "io/DicomCaseImport.h"
#include "io/DicomExport.h"
#include "io/DicomImport.h"
#include "io/DicomScan.h"

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcfilefo.h>
#include <dcmtk/dcmdata/dcpixel.h>
#include <dcmtk/dcmdata/dcpixseq.h>
#include <dcmtk/dcmdata/dcpxitem.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <string>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

using namespace volfocus;
using io::CaseInfo, io::chooseSeries, io::completeCaseInfo, io::importDicomSeries, io::loadCase, io::scanDicom,
    io::writeCase, io::writeDicomSeries;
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

// A shell command's median wall time, and in `cpuMs` the median of the
// processor time (user and system) its processes took; fails the bench
// when it fails. On a shared machine the wall time also holds waits for
// the cores and for the disk (volfocus-import flushes its case, fsync).
double commandMs(int runs, const std::string& command, double& cpuMs) {
    std::vector<double> cpu;
    const double wall = medianMs(runs, [&] {
        rusage before{};
        ::getrusage(RUSAGE_CHILDREN, &before);
        const int status = std::system((command + " > /dev/null 2>&1").c_str());
        if (status != 0) fail(format("'{}' failed ({}).", command, status));
        rusage after{};
        ::getrusage(RUSAGE_CHILDREN, &after);
        const auto ms = [](const timeval& t) {
            return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_usec) / 1e3;
        };
        cpu.push_back(ms(after.ru_utime) - ms(before.ru_utime) + ms(after.ru_stime) - ms(before.ru_stime));
    });
    std::sort(cpu.begin(), cpu.end());
    cpuMs = cpu[cpu.size() / 2];
    return wall;
}

std::string fixed(double value, int digits) {
    char text[32];
    std::snprintf(text, sizeof text, "%.*f", digits, value);
    return text;
}

std::string loadAverage() {
    double load[3] = {0, 0, 0};
    if (::getloadavg(load, 3) != 3) return "unknown";
    return fixed(load[0], 2) + " " + fixed(load[1], 2) + " " + fixed(load[2], 2);
}

bool installed(const std::string& tool) {
    return std::system(("command -v " + tool + " > /dev/null 2>&1").c_str()) == 0;
}

// The uncompressed series in `from` again as JPEG 2000 lossless (PS3.5
// A.4.4, 1.2.840.10008.1.2.4.90) in `to`: each slice's words encoded by
// opj_compress (OpenJPEG, the library the importer decodes with), one
// fragment per frame.
void writeJpeg2000Copy(const fs::path& from, const fs::path& to, const fs::path& scratch) {
    fs::create_directories(to);
    fs::create_directories(scratch);
    for (const auto& entry : fs::directory_iterator(from)) {
        DcmFileFormat file;
        if (file.loadFile(entry.path().c_str()).bad()) continue;
        DcmDataset& ds = *file.getDataset();
        Uint16 rows = 0, columns = 0, pixelRepresentation = 0;
        const Uint16* words = nullptr;
        unsigned long count = 0;
        ds.findAndGetUint16(DCM_Rows, rows);
        ds.findAndGetUint16(DCM_Columns, columns);
        ds.findAndGetUint16(DCM_PixelRepresentation, pixelRepresentation);
        if (ds.findAndGetUint16Array(DCM_PixelData, words, &count).bad() ||
            count != std::size_t{rows} * std::size_t{columns})
            fail(format("'{}' holds no 16-bit pixel data of {} x {}.", entry.path().string(), columns, rows));
        const fs::path raw = scratch / "slice.rawl";
        const fs::path j2k = scratch / "slice.j2k";
        std::ofstream(raw, std::ios::binary)
            .write(reinterpret_cast<const char*>(words), static_cast<std::streamsize>(count * 2));
        const std::string command = format("opj_compress -i '{}' -o '{}' -F {},{},1,16,{} > /dev/null 2>&1",
                                           raw.string(), j2k.string(), columns, rows, pixelRepresentation ? "s" : "u");
        if (std::system(command.c_str()) != 0) fail(format("'{}' failed.", command));
        std::ifstream in(j2k, std::ios::binary);
        std::vector<Uint8> codestream((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        if (codestream.size() % 2) codestream.push_back(0);  // items have even lengths
        auto* sequence = new DcmPixelSequence(DCM_PixelSequenceTag);
        auto* offsets = new DcmPixelItem(DCM_PixelItemTag);
        sequence->insert(offsets);
        DcmOffsetList list;
        sequence->storeCompressedFrame(list, codestream.data(), static_cast<Uint32>(codestream.size()), 0);
        offsets->createOffsetTable(list);
        auto* pixelData = new DcmPixelData(DCM_PixelData);
        pixelData->putOriginalRepresentation(EXS_JPEG2000LosslessOnly, nullptr, sequence);
        ds.insert(pixelData, true);
        if (file.saveFile((to / entry.path().filename()).c_str(), EXS_JPEG2000LosslessOnly).bad())
            fail(format("Cannot write '{}'.", (to / entry.path().filename()).string()));
    }
}

// The whole volfocus-import command (scan, decode, resample, body mask,
// checksum, case written) on one thread and on every core, beside dcm2niix
// on the same files; the JPEG 2000 rows also against the uncompressed
// import with the same threads. Then, where eatmydata is installed, the
// uncompressed import with fsync a no-op: dcm2niix flushes nothing, so that
// row is the like-for-like comparison (volfocus-import itself always
// flushes, core/AtomicFile.h). One table, one run.
void commandRows(const fs::path& uncompressed, const fs::path& jpeg2000, const fs::path& work, int runs) {
    const bool dcm2niix = installed("dcm2niix");
    const int cores = availableCores();
    std::printf("\n| series (183 slices, 512 x 512) | threads | volfocus-import (CPU) | dcm2niix (CPU) | x dcm2niix | "
                "x uncompressed, same threads |\n|---|---:|---:|---:|---:|---:|\n");
    std::map<int, double> plain;
    struct Row {
        const char* name;
        fs::path source;
        const char* wrapper;
    };
    std::vector<Row> rows{{"uncompressed", uncompressed, ""}, {"JPEG 2000 lossless", jpeg2000, ""}};
    if (installed("eatmydata")) rows.push_back({"uncompressed, not flushed (eatmydata)", uncompressed, "eatmydata "});
    std::map<fs::path, std::pair<double, double>> nii;
    for (const Row& row : rows) {
        if (dcm2niix && !nii.count(row.source)) {
            const fs::path out = work / "nii";
            fs::create_directories(out);
            double niiCpuMs = 0;
            const double niiMs = commandMs(
                runs, format("dcm2niix -z n -b n -f bench -w 1 -o '{}' '{}'", out.string(), row.source.string()),
                niiCpuMs);
            nii[row.source] = {niiMs, niiCpuMs};
        }
        const auto [niiMs, niiCpuMs] = dcm2niix ? nii[row.source] : std::pair{0.0, 0.0};
        for (const int threads : {1, 0}) {
            double cpuMs = 0;
            const double ms =
                commandMs(runs,
                          format("{}'{}' --force --threads {} '{}' '{}'", row.wrapper, VOLFOCUS_IMPORT_BINARY, threads,
                                 row.source.string(), (work / "case-cli").string()),
                          cpuMs);
            const bool isPlain = row.source == uncompressed;
            if (isPlain && !*row.wrapper) plain[threads] = ms;
            const std::string threadsText = threads == 0 ? format("all ({})", cores) : "1";
            const std::string niiText =
                dcm2niix ? fixed(niiMs, 0) + " ms (" + fixed(niiCpuMs, 0) + ")" : std::string("not installed");
            const std::string niiRatio = dcm2niix ? fixed(ms / niiMs, 2) : std::string();
            const std::string plainRatio = fixed(ms / plain[threads], 2);
            std::printf("| %s | %s | %.0f ms (%.0f) | %s | %s | %s |\n", row.name, threadsText.c_str(), ms, cpuMs,
                        niiText.c_str(), niiRatio.c_str(), plainRatio.c_str());
        }
    }
}

// volfocus-import's stages in this process, medians: scan the headers and
// choose the series; decode, sort and resample (importDicomSeries); the
// body mask and preset (completeCaseInfo); the case written and flushed
// (writeCase: checksum, volume.raw, thumbnail, case.json, fsync each).
void stageRows(const std::vector<std::pair<const char*, fs::path>>& sources, const fs::path& work, int runs) {
    std::printf("\n| series (in this process) | threads | scan | decode | body mask | write + flush | total |\n"
                "|---|---:|---:|---:|---:|---:|---:|\n");
    for (const auto& source : sources) {
        for (const int threads : {1, 0}) {
            std::vector<double> scanMs, decodeMs, maskMs, writeMs, totalMs;
            for (int r = 0; r < runs; ++r) {
                using Clock = std::chrono::steady_clock;
                const auto since = [](Clock::time_point t) {
                    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
                };
                const auto t0 = Clock::now();
                auto scan = scanDicom(source.second);
                if (!scan) fail(scan.error().message);
                std::vector<std::string> notes;
                auto series = chooseSeries(*scan, std::nullopt, notes);
                if (!series) fail(series.error().message);
                scanMs.push_back(since(t0));
                const auto t1 = Clock::now();
                io::ImportLimits limits;
                limits.threads = threads;
                auto imported = importDicomSeries(**series, limits);
                if (!imported) fail(imported.error().message);
                decodeMs.push_back(since(t1));
                const auto t2 = Clock::now();
                if (auto done = completeCaseInfo(imported->volume, imported->info, threads); !done)
                    fail(done.error().message);
                maskMs.push_back(since(t2));
                const auto t3 = Clock::now();
                if (auto written = writeCase(work / "case-stages", imported->volume, imported->info, {true}); !written)
                    fail(written.error().message);
                writeMs.push_back(since(t3));
                totalMs.push_back(since(t0));
            }
            const auto median = [](std::vector<double> ms) {
                std::sort(ms.begin(), ms.end());
                return ms[ms.size() / 2];
            };
            const std::string threadsText = threads == 0 ? format("all ({})", availableCores()) : "1";
            std::printf("| %s | %s | %.0f ms | %.0f ms | %.0f ms | %.0f ms | %.0f ms |\n", source.first,
                        threadsText.c_str(), median(scanMs), median(decodeMs), median(maskMs), median(writeMs),
                        median(totalMs));
        }
    }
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

    std::printf("Load average at the start: %s\n\n", loadAverage().c_str());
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
    writeJpeg2000Copy(work / "dicom", work / "dicom-j2k", work / "scratch");
    commandRows(work / "dicom", work / "dicom-j2k", work, 5);
    stageRows({{"uncompressed", work / "dicom"}, {"JPEG 2000 lossless", work / "dicom-j2k"}}, work, 5);
    std::printf("\nLoad average at the end: %s\n", loadAverage().c_str());
    fs::remove_all(work);
    return 0;
}
