#include "io/DicomCaseImport.h"

#include "core/BodyMask.h"
#include "core/RenderPreset.h"
#include "io/DicomScan.h"

namespace volfocus::io {

namespace fs = std::filesystem;

Result<ImportedCase> importDicomCase(const fs::path& source, const DicomCaseRequest& request, DicomCaseNotes& notes) {
    VOLFOCUS_TRY(auto scan, scanDicom(source));
    notes.skipped = scan.notes;
    VOLFOCUS_TRY(auto chosen, chooseSeries(scan, request.series, notes.choice));
    VOLFOCUS_TRY(auto imported, importDicomSeries(*chosen, request.limits));
    CaseInfo& info = imported.info;
    info.source = fs::absolute(source).lexically_normal().string();
    info.warnings.insert(info.warnings.begin(), notes.choice.begin(), notes.choice.end());
    return imported;
}

Result<void> completeCaseInfo(const Volume& volume, CaseInfo& info, int threads) {
    // The kiosk finds the same mask again when it loads the case.
    if (info.modality == "CT") {
        BodyMaskParams params;
        params.threads = threads;
        VOLFOCUS_TRY(auto mask, computeBodyMask(volume, params));
        info.outsideBodyVoxels = mask.outsideVoxels;
    }
    const HuRange range = volume.huRange();
    info.preset = defaultPreset(info.modality, range.min, range.max).name;
    return success();
}

}  // namespace volfocus::io
