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
#include <string_view>
#include <vector>

namespace volfocus::io {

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

inline constexpr std::size_t kMaxCaseIdBytes = 128;

// The folder of the case `caseId` in `library`, for a case id that comes
// from outside (a command line, a session recording, a persisted view
// state): the id names exactly one folder of the library, so it is refused
// when it is empty, longer than kMaxCaseIdBytes, "." or "..", hidden
// (starts with '.', as the temporary folders of cases being written do),
// contains '/' or a backslash, starts or ends with a space, or holds any byte
// outside printable ASCII (control characters, DEL, UTF-8). The message
// names the id with such bytes escaped (\xNN) so that it can be logged.
// Only the name is checked: whether the folder exists is loadCase's
// business, and a case folder that an administrator made a symbolic link is
// followed.
Result<std::filesystem::path> caseDirectory(const std::filesystem::path& library, std::string_view caseId);

// Every sub-folder of the library, sorted by id. Fails only when the library
// folder itself cannot be read; hidden folders (temporary cases being
// written) are not cases.
Result<std::vector<CaseSummary>> listCases(const std::filesystem::path& library, bool verifyChecksums = false);

struct LoadedCase {
    CaseSummary summary;
    Volume volume;  // owns its voxels: a copy, independent of the file
};

// Reads volume.raw into memory the Volume owns (MappedFile::copyOf),
// verifies the copy's checksum and wraps it. Once loaded, the case no longer
// depends on its folder: it may be removed, replaced, truncated or rewritten
// in place while the viewer shows it, and the voxels stay the ones that were
// verified. A mapping of the file would not survive that: reading a page of
// a mapped file that was truncated raises SIGBUS and kills the kiosk, and a
// file rewritten in place changes under a private mapping (io/MappedFile.h).
// The copy costs one read of the file; bench/ImportBench's "open case" row.
Result<LoadedCase> loadCase(const std::filesystem::path& caseDir);
// loadCase(caseDirectory(library, caseId)).
Result<LoadedCase> loadCase(const std::filesystem::path& library, std::string_view caseId);

struct Snapshot;

// Viewer states saved with a case (planning: "save a snapshot into the
// case"), as thesis .sna files in CASE_DIR/snapshots/. Names are letters,
// digits, '-' and '_' (at most 64), so a name can never leave the folder.
Result<std::filesystem::path> saveCaseSnapshot(const std::filesystem::path& caseDir, const std::string& name,
                                               const Snapshot& snapshot);
// The saved names, sorted.
std::vector<std::string> listCaseSnapshots(const std::filesystem::path& caseDir);

}  // namespace volfocus::io
