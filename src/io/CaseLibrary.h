#pragma once
// The case library: a folder of case folders (io/CaseFile.h), by default
// /var/lib/volfocus/cases, or the folder named by an option or by the
// VOLFOCUS_CASES environment variable. Each case is listed with its summary;
// a case that fails any check (unreadable case.json, unknown schema, a
// volume.raw of the wrong size or checksum) is listed as broken with the
// reason and is never loaded.

#include "core/Result.h"
#include "core/Volume.h"
#include "io/CaseInfo.h"

#include <glm/vec3.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace volfocus {

inline constexpr const char* kDefaultCaseLibrary = "/var/lib/volfocus/cases";
inline constexpr const char* kCaseLibraryEnv = "VOLFOCUS_CASES";

// The option if given, else $VOLFOCUS_CASES if set and not empty, else the
// default.
std::filesystem::path caseLibraryPath(const std::optional<std::filesystem::path>& option);

struct CaseSummary {
    std::string id;  // the folder name
    std::filesystem::path dir;
    bool broken = false;
    std::string problem;  // why it is broken, a sentence naming the file
    CaseInfo info;
    VolumeGeometry geometry;
    HuRange huRange;
    std::uint64_t volumeBytes = 0;
    std::string checksum;
    std::filesystem::path thumbnail;  // empty when the case has none
};

// Reads and checks one case's case.json and the size of its volume.raw
// (cheap); `verifyChecksum` also reads the whole volume.
CaseSummary summarizeCase(const std::filesystem::path& caseDir, bool verifyChecksum = false);

// Every sub-folder of the library, sorted by id. Fails only when the library
// folder itself cannot be read; hidden folders (temporary cases being
// written) are not cases.
Result<std::vector<CaseSummary>> listCases(const std::filesystem::path& library, bool verifyChecksums = false);

struct LoadedCase {
    CaseSummary summary;
    Volume volume;  // views the memory-mapped volume.raw
};

// Maps volume.raw, verifies its checksum and wraps it in a Volume.
Result<LoadedCase> loadCase(const std::filesystem::path& caseDir);

struct Snapshot;

// Viewer states saved with a case (planning: "save a snapshot into the
// case"), as thesis .sna files in CASE_DIR/snapshots/. Names are letters,
// digits, '-' and '_' (at most 64), so a name can never leave the folder.
Result<std::filesystem::path> saveCaseSnapshot(const std::filesystem::path& caseDir, const std::string& name,
                                               const Snapshot& snapshot);
// The saved names, sorted.
std::vector<std::string> listCaseSnapshots(const std::filesystem::path& caseDir);

} // namespace volfocus
