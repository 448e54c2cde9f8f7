#include "kiosk/CaseLoader.h"

#include "core/CaseDefaults.h"
#include "core/Format.h"
#include "core/RenderPreset.h"
#include "core/Shading.h"
#include "io/CaseLibrary.h"

#include <chrono>
#include <tuple>

namespace volfocus::kiosk {

std::vector<CaseEntry> builtInCases() {
    std::vector<CaseEntry> cases;
    for (auto [id, size, description] :
         {std::tuple{"phantom-small", CtaPhantomSize::Small, "CTA head phantom 128x128x96"},
          std::tuple{"phantom-full", CtaPhantomSize::Full, "CTA head phantom 512x512x183"},
          std::tuple{"phantom-tiny", CtaPhantomSize::Tiny, "CTA head phantom 64x64x48"}}) {
        ui::CaseTile t{id, "PHANTOM^CTA", "VF-PH-0001", "20260101", description, false, "", false, "", false, {}};
        cases.push_back({t, size, {}});
    }
    return cases;
}

std::vector<std::string> builtInCaseIds() {
    std::vector<std::string> ids;
    for (const auto& c : builtInCases()) ids.push_back(c.tile.id);
    return ids;
}

ui::CaseLook caseLook(const LoadedVolume& volume) {
    ui::CaseLook look;
    // A preset that is not built in (defaultPreset's fallback) is none.
    if (findPreset(volume.preset)) look.preset = volume.preset;
    look.bodyMask = volume.bodyMask.has_value();
    look.bodyBox = bodyBox(volume.bodyMask);
    return look;
}

Result<std::vector<CaseEntry>> libraryCases(const std::filesystem::path& library) {
    // A new machine has none yet: no fault, so the sentence says how to fill it.
    std::error_code ignored;
    if (!std::filesystem::exists(library, ignored)) {
        return Error{format("No case library at {} yet, so the built-in phantoms are listed; volfocus-import "
                            "puts prepared cases there.",
                            library.string())};
    }
    auto listed = io::listCases(library);
    if (!listed) return listed.error();
    std::vector<CaseEntry> entries;
    for (const auto& c : *listed) entries.push_back({caseTile(c), std::nullopt, c.dir});
    return entries;
}

ui::CaseTile caseTile(const io::CaseSummary& c) {
    ui::CaseTile t;
    t.id = c.id;
    t.patientName = c.info.patientName;
    t.patientId = c.info.patientId;
    t.studyDate = c.info.studyDate;
    t.description = c.info.studyDescription.empty() ? c.info.seriesDescription : c.info.studyDescription;
    t.broken = c.broken;
    t.problem = c.problem;
    t.thumbnail = c.thumbnail.string();
    t.resampled = c.info.resampled;
    t.warnings = c.info.warnings;
    return t;
}

Result<LoadedVolume> prepareVolume(Volume volume, const FocusRegion& focus, const std::string& modality,
                                   const std::string& casePreset) {
    LoadedVolume out{std::move(volume), focus, {}, std::nullopt, {}, {}, {}, {}, std::nullopt};
    out.emptySpace = computeEmptySpaceRanges(out.volume);
    if (gradientTextureFits(out.volume.dimensions())) out.gradients = packGradients(out.volume);
    // The importer's choice; a case from before presets chooses the same way.
    out.preset = startingPreset(casePreset, modality, out.volume.huRange()).name;
    if (modality == "CT") {
        auto mask = computeBodyMask(out.volume);
        if (!mask) return mask.error();
        out.bodyMask = std::move(mask.value());
        out.maskedEmptySpace = hideOutsideBody(out.emptySpace, *out.bodyMask);
    }
    return out;
}

void CaseLoader::start(const std::vector<CaseEntry>& cases, const std::string& id, const std::filesystem::path& library,
                       bool forPlayback, std::int64_t nowUs) {
    const CaseEntry* entry = nullptr;
    for (const auto& c : cases)
        if (c.tile.id == id) entry = &c;
    id_ = id;
    forPlayback_ = forPlayback;
    startUs_ = nowUs;
    if (!entry) {
        std::promise<Result<LoadedVolume>> p;
        p.set_value(Error{volfocus::format("There is no case \"{}\" in the case library {} nor among the built-in "
                                           "phantoms (phantom-small, phantom-full, phantom-tiny).",
                                           id, library.string())});
        future_ = p.get_future();
        return;
    }
    if (entry->phantom) {
        const CtaPhantomParams params = ctaPhantomParams(*entry->phantom);
        future_ = std::async(std::launch::async, [params, tile = entry->tile]() -> Result<LoadedVolume> {
            auto phantom = makeCtaPhantom(params);
            if (!phantom) return phantom.error();
            auto prepared = prepareVolume(std::move(phantom->volume), phantom->defaultFocus, "CT");  // in HU
            if (prepared) prepared->tile = tile;
            return prepared;
        });
        return;
    }
    const std::filesystem::path dir = entry->dir;
    future_ = std::async(std::launch::async, [dir]() -> Result<LoadedVolume> {
        auto loaded = io::loadCase(dir);
        if (!loaded) return loaded.error();
        const VolumeGeometry& g = loaded->volume.geometry();
        // The case's own focus if its importer knew one, else the middle.
        const FocusRegion focus = loaded->summary.info.defaultFocus.value_or(
            focusAroundVoxel(g, (glm::dvec3(g.dimensions) - 1.0) * 0.5, 20.0));
        auto prepared =
            prepareVolume(std::move(loaded->volume), focus, loaded->summary.info.modality, loaded->summary.info.preset);
        if (prepared) {
            prepared->tile = caseTile(loaded->summary);
            prepared->source = loaded->summary.info;
        }
        return prepared;
    });
}

std::optional<Result<LoadedVolume>> CaseLoader::take(bool wait) {
    if (!future_.valid()) return std::nullopt;
    if (!wait && future_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return std::nullopt;
    return future_.get();
}

}  // namespace volfocus::kiosk
