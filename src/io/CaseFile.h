#pragma once
// A case on disk: a folder holding
//   case.json      what the case is (schema below, kCaseSchemaVersion)
//   volume.raw     int16 little endian, x fastest, then y, then z
//   thumbnail.png  a small axial picture for the case selector
// written into a temporary folder beside the target and renamed into place,
// so that a crash or a bad input never leaves half a case behind.
//
// case.json keys other tools rely on: dimensions [nx, ny, nz], spacing_mm
// [sx, sy, sz], voxel_to_lps (4 rows of 4: voxel (i, j, k, 1) to LPS mm),
// hu_range [min, max], patient {name, id}, series {uid, description,
// modality}, resampled, outside_body_voxels, preset, warnings [strings]; and volume {file, format, bytes,
// checksum} for the loader.

#include "core/Result.h"
#include "core/Volume.h"
#include "io/CaseInfo.h"
#include "io/Json.h"

#include <filesystem>
#include <functional>

namespace volfocus::io {

inline constexpr const char* kCaseJsonName = "case.json";
inline constexpr const char* kVolumeRawName = "volume.raw";
inline constexpr const char* kThumbnailName = "thumbnail.png";
inline constexpr int kThumbnailSide = 128;

// The case.json document for a volume whose volume.raw has `checksum`.
Json caseJson(const Volume& volume, const CaseInfo& info, const std::string& checksum);

struct WriteCaseOptions {
    bool replace = false;  // replace an existing case folder of that name
    // Work on the case's description that may run while volume.raw goes to
    // disk (the importer's body mask, which only case.json needs): called
    // with a copy of `info` once volume.raw is written and its flush begun,
    // before the flush is awaited. Its error ends the write, leaving nothing.
    std::function<Result<void>(CaseInfo&)> whileFlushing = nullptr;
    // Run whileFlushing on a thread of its own from the start, beside the
    // write of volume.raw (the kernel's copy of 96 MB into the page cache
    // takes a core for 0.1 to 0.2 s): for a caller allowed two cores.
    bool besideTheWrite = false;
};

// Where writeCase will put a case, checked before any work is done: the
// parent folder exists and is writable, and the target is free (or a case
// that `replace` allows to overwrite). The importer asks first so that a
// mistyped destination fails before a long scan, not after it.
struct CaseDestination {
    std::filesystem::path parent;
    std::filesystem::path name;
    std::filesystem::path finalPath;
    bool exists = false;
};
Result<CaseDestination> checkCaseDestination(const std::filesystem::path& caseDir,
                                             const WriteCaseOptions& options = {});

// The summary JSON of what was written (the contents of case.json).
Result<Json> writeCase(const std::filesystem::path& caseDir, const Volume& volume, const CaseInfo& info,
                       const WriteCaseOptions& options = {});

// The volume's bytes as volume.raw holds them (little endian).
std::span<const std::byte> volumeBytes(const Volume& volume);

}  // namespace volfocus::io
