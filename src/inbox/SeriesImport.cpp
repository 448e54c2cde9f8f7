#include "inbox/SeriesImport.h"

#include "core/Format.h"
#include "inbox/Spool.h"
#include "io/CaseFile.h"
#include "io/CaseLibrary.h"
#include "io/Checksum.h"
#include "io/DicomCaseImport.h"

#include <cctype>

namespace volfocus::inbox {

namespace fs = std::filesystem;

namespace {

constexpr int kMaxSuffix = 99;

// Letters and digits only, at most `limit`: the id must stay one plain
// folder name (io/CaseLibrary.h caseDirectory) whatever the data set holds.
std::string plain(const std::string& text, std::size_t limit, const char* fallback) {
    std::string kept;
    for (const char c : text)
        if (std::isalnum(static_cast<unsigned char>(c)) && kept.size() < limit) kept += c;
    return kept.empty() ? fallback : kept;
}

std::string baseCaseId(const io::CaseInfo& info, const std::string& seriesKey) {
    return format("{}-{}-{}-{}", plain(info.studyDate, 8, "undated"), plain(info.modality, 8, "OT"), info.seriesNumber,
                  seriesKey.substr(0, 8));
}

}  // namespace

SeriesImportOutcome importSpooledSeries(const SpooledSeries& series, const fs::path& library,
                                        const io::ImportLimits& limits) {
    SeriesImportOutcome outcome;
    io::DicomCaseRequest request;
    request.limits = limits;
    io::DicomCaseNotes notes;
    auto imported = io::importDicomCase(series.dir, request, notes);
    if (!imported) {
        outcome.message = imported.error().message;
        return outcome;
    }
    io::CaseInfo& info = imported->info;
    // The spool folder is gone once the case is written: say where it came from.
    info.source = format("volfocus-inbox, series {}", series.key);
    auto completed = io::completeCaseInfo(imported->volume, info);
    if (!completed) {
        outcome.message = completed.error().message;
        return outcome;
    }
    outcome.slices = imported->volume.dimensions().z;
    const std::string checksum = io::volumeChecksum(io::volumeBytes(imported->volume));
    const std::string base = baseCaseId(info, series.key);
    for (int suffix = 1; suffix <= kMaxSuffix; ++suffix) {
        const std::string id = suffix == 1 ? base : format("{}-{}", base, suffix);
        auto dir = io::caseDirectory(library, id);
        if (!dir) {
            outcome.message = dir.error().message;
            return outcome;
        }
        std::error_code ec;
        if (fs::exists(*dir, ec)) {
            const io::CaseSummary existing = io::summarizeCase(*dir);
            if (!existing.broken && existing.checksum == checksum && existing.info.seriesUid == info.seriesUid) {
                outcome.kind = SeriesImportOutcome::Kind::alreadyInLibrary;
                outcome.caseId = id;
                return outcome;
            }
            continue;
        }
        auto written = io::writeCase(*dir, imported->volume, info);
        if (!written) {
            outcome.message = written.error().message;
            return outcome;
        }
        outcome.kind = SeriesImportOutcome::Kind::written;
        outcome.caseId = id;
        return outcome;
    }
    outcome.message = format("The library '{}' already holds {} other cases named {}...; none was overwritten.",
                             library.string(), kMaxSuffix, base);
    return outcome;
}

}  // namespace volfocus::inbox
