// A DICOM file as the importer reads it (io/DicomScan.h, io/DicomImport.h):
// header scan, series choice and import to HU, through the real DCMTK.
// DCMTK reads files, so each input is written to a scratch file first.

#include "io/DicomImport.h"
#include "io/DicomScan.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <unistd.h>

namespace {
const std::filesystem::path& scratchFile() {
    static const std::filesystem::path path = [] {
        const char* shm = "/dev/shm";
        const std::filesystem::path dir = std::filesystem::exists(shm) ? shm : std::filesystem::temp_directory_path();
        return dir / ("volfocus-dicom-fuzz-" + std::to_string(::getpid()) + ".dcm");
    }();
    return path;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    {
        std::ofstream out(scratchFile(), std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    }
    const auto scan = volfocus::io::scanDicom(scratchFile());
    if (scan) {
        std::vector<std::string> notes;
        const auto series = volfocus::io::chooseSeries(*scan, std::nullopt, notes);
        if (series) {
            volfocus::io::ImportLimits limits;
            limits.maxBytes = std::size_t{64} << 20;  // a fuzzer must not be able to exhaust memory
            const auto imported = volfocus::io::importDicomSeries(**series, limits);
            if (!imported && imported.error().message.empty()) std::abort();
        }
    } else if (scan.error().message.empty()) {
        std::abort();
    }
    std::error_code ec;
    std::filesystem::remove(scratchFile(), ec);
    return 0;
}
