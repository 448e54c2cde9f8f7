#pragma once
// Opening a case: the volume is read (library) or generated (phantom) and
// prepared on a worker thread, so that the render thread keeps drawing the
// loading screen; the render thread takes the result once it is ready.

#include "core/BodyMask.h"
#include "core/CtaPhantom.h"
#include "core/EmptySpaceMap.h"
#include "core/FocusRegion.h"
#include "core/Result.h"
#include "core/Volume.h"
#include "io/CaseInfo.h"
#include "kiosk/ui/Scene.h"
#include "kiosk/ui/UiMachine.h"

#include <cstdint>
#include <filesystem>
#include <future>
#include <optional>
#include <string>
#include <vector>

namespace volfocus::io {
struct CaseSummary;
}

namespace volfocus::kiosk {

// A case the kiosk can open: from the case library (src/io), or one of the
// built-in CTA phantoms (generated on demand, always there).
struct CaseEntry {
    ui::CaseTile tile;
    std::optional<CtaPhantomSize> phantom;  // built in
    std::filesystem::path dir;              // library case folder
};

// What the loading thread hands the render thread: the volume, where to
// look first, and what takes a pass over the volume (its empty space ranges,
// the body mask, the value range the preset is chosen by), computed there
// too so the render thread (which only uploads them) keeps drawing the
// loading screen.
struct LoadedVolume {
    Volume volume;
    FocusRegion defaultFocus;
    EmptySpaceRanges emptySpace;
    // CT only (the mask's threshold is in HU); it stays here, beside the
    // volume, for as long as the case is open: the 3D view's renderer keeps
    // its texture by this address.
    std::optional<BodyMask> bodyMask;
    EmptySpaceRanges maskedEmptySpace;  // emptySpace less what bodyMask hides
    std::string preset;                 // startingPreset: the importer's choice, else by modality and values
    // core/Shading.h's packGradients where gradientTextureFits:
    // uploaded a slab a frame (GpuVolume::startGradients); empty otherwise.
    std::vector<std::uint16_t> gradients;
    // Who and what the voxels are, as read with them: the header shows it
    // while the case is open, even after its folder was removed or replaced.
    ui::CaseTile tile;
    // Where a library case came from (its study, series and patient), for
    // the results sent to the PACS (kiosk/PacsSend.h); none for a built-in
    // phantom.
    std::optional<io::CaseInfo> source;
};

// The body mask, the default preset and the empty space (with and without
// what the mask hides) of a loaded volume
// of `modality` (phantoms: "CT"); on the loading thread.
Result<LoadedVolume> prepareVolume(Volume volume, const FocusRegion& focus, const std::string& modality,
                                   const std::string& casePreset = {});

std::vector<CaseEntry> builtInCases();
std::vector<std::string> builtInCaseIds();

// How a loaded case first looks: its preset where one of that name is built
// in, and its body box framed where the mask found a body.
ui::CaseLook caseLook(const LoadedVolume& volume);

// A library case as its tile shows it (broken, resampled, warnings too).
ui::CaseTile caseTile(const io::CaseSummary& summary);

// The library's cases (each a tile, broken ones too), or the sentence why
// there is none; the kiosk lists them before the built-in phantoms.
Result<std::vector<CaseEntry>> libraryCases(const std::filesystem::path& library);

// One load at a time: start() and cancel() drop the load before, whose
// result is never shown (dropping a std::async future waits for its thread).
class CaseLoader {
public:
    // Starts loading case `id` of `cases` (a case not among them fails with
    // a sentence naming the library). `forPlayback`: a session plays once it
    // is loaded.
    void start(const std::vector<CaseEntry>& cases, const std::string& id, const std::filesystem::path& library,
               bool forPlayback, std::int64_t nowUs);
    // The result once it is ready (at once when `wait`), taken once.
    std::optional<Result<LoadedVolume>> take(bool wait);
    void cancel() { future_ = {}; }
    bool busy() const { return future_.valid(); }

    const std::string& caseId() const { return id_; }
    bool forPlayback() const { return forPlayback_; }
    std::int64_t startUs() const { return startUs_; }

private:
    std::future<Result<LoadedVolume>> future_;
    std::string id_;
    bool forPlayback_ = false;
    std::int64_t startUs_ = 0;
};

}  // namespace volfocus::kiosk
