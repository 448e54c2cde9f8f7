#include "io/CaseFile.h"

#include "core/AtomicFile.h"
#include "core/Format.h"
#include "io/Checksum.h"
#include "io/SliceImage.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <cstring>
#include <exception>
#include <fcntl.h>
#include <optional>
#include <thread>
#include <unistd.h>

namespace volfocus::io {

namespace fs = std::filesystem;

static_assert(std::endian::native == std::endian::little,
              "volume.raw is little endian; a big-endian build must swap bytes on write and load");

namespace {

Json vec3(glm::dvec3 v) { return Json::numbers({v.x, v.y, v.z}); }

// Removes a temporary folder unless released.
struct TemporaryDir {
    fs::path path;
    ~TemporaryDir() {
        if (!path.empty()) {
            std::error_code ec;
            fs::remove_all(path, ec);
        }
    }
};

struct OpenFile {
    int fd = -1;
    ~OpenFile() {
        if (fd >= 0) ::close(fd);
    }
};

Result<void> writeAll(int fd, std::span<const std::byte> bytes, const fs::path& path) {
    const std::byte* data = bytes.data();
    std::size_t left = bytes.size();
    while (left > 0) {
        const ssize_t n = ::write(fd, data, left);
        if (n < 0) {
            if (errno == EINTR) continue;
            return Error{format("Cannot write '{}': {}.", path.string(), std::strerror(errno))};
        }
        data += n;
        left -= static_cast<std::size_t>(n);
    }
    return success();
}

// The caller's work, with nothing thrown escaping the thread it runs on.
Result<void> guarded(const std::function<Result<void>(CaseInfo&)>& work, CaseInfo& info) {
    try {
        return work(info);
    } catch (const std::exception& e) {
        return Error{format("Completing the case's description failed: {}.", e.what())};
    }
}

Result<void> syncDirectory(const fs::path& dir) {
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
    if (fd < 0) return Error{format("Cannot open '{}' to flush it: {}.", dir.string(), std::strerror(errno))};
    const int rc = ::fsync(fd);
    const int err = errno;
    ::close(fd);
    if (rc != 0) return Error{format("Cannot flush '{}' to disk: {}.", dir.string(), std::strerror(err))};
    return success();
}

// The thumbnail's window: the first DICOM preset, or the 1st to 99th
// percentile of the values so that any modality shows something.
WindowRamp thumbnailWindow(const Volume& volume, const CaseInfo& info) {
    if (!info.windows.empty()) return {info.windows.front().centre, std::max(1.0, info.windows.front().width)};
    std::vector<std::size_t> histogram(65536, 0);
    for (const int16_t v : volume.voxels()) ++histogram[static_cast<std::size_t>(v + 32768)];
    const std::size_t total = volume.voxels().size();
    std::size_t seen = 0;
    double low = volume.huRange().min;
    double high = volume.huRange().max;
    bool haveLow = false;
    for (std::size_t b = 0; b < histogram.size(); ++b) {
        seen += histogram[b];
        if (!haveLow && seen * 100 >= total) {
            low = static_cast<double>(b) - 32768.0;
            haveLow = true;
        }
        if (seen * 100 >= total * 99) {
            high = static_cast<double>(b) - 32768.0;
            break;
        }
    }
    return {0.5 * (low + high), std::max(1.0, high - low)};
}

}  // namespace

std::span<const std::byte> volumeBytes(const Volume& volume) { return std::as_bytes(volume.voxels()); }

Json caseJson(const Volume& volume, const CaseInfo& info, const std::string& checksum) {
    const VolumeGeometry& g = volume.geometry();
    Json doc;
    doc["schema_version"] = kCaseSchemaVersion;
    doc["dimensions"] = Json::numbers({static_cast<double>(g.dimensions.x), static_cast<double>(g.dimensions.y),
                                       static_cast<double>(g.dimensions.z)});
    doc["spacing_mm"] = vec3(g.spacingMm);
    Json::Array rows;
    for (int r = 0; r < 4; ++r) {
        rows.push_back(Json::numbers({g.voxelToLps[0][r], g.voxelToLps[1][r], g.voxelToLps[2][r], g.voxelToLps[3][r]}));
    }
    doc["voxel_to_lps"] = std::move(rows);
    doc["hu_range"] =
        Json::numbers({static_cast<double>(volume.huRange().min), static_cast<double>(volume.huRange().max)});
    doc["patient"]["name"] = info.patientName;
    doc["patient"]["id"] = info.patientId;
    doc["study"]["date"] = info.studyDate;
    doc["study"]["description"] = info.studyDescription;
    doc["study"]["uid"] = info.studyUid;
    doc["series"]["uid"] = info.seriesUid;
    doc["series"]["description"] = info.seriesDescription;
    doc["series"]["modality"] = info.modality;
    doc["series"]["number"] = info.seriesNumber;
    doc["patient"]["birth_date"] = info.patientBirthDate;
    doc["patient"]["sex"] = info.patientSex;
    doc["study"]["time"] = info.studyTime;
    doc["study"]["id"] = info.studyId;
    doc["study"]["accession_number"] = info.accessionNumber;
    doc["study"]["referring_physician"] = info.referringPhysician;
    doc["series"]["frame_of_reference_uid"] = info.frameOfReferenceUid;
    doc["series"]["sop_class_uid"] = info.sopClassUid;
    doc["series"]["character_set"] = info.characterSet;
    Json::Array instances;
    for (const std::string& uid : info.sopInstanceUids) instances.push_back(Json(uid));
    doc["series"]["sop_instance_uids"] = std::move(instances);
    Json::Array windows;
    for (const WindowPreset& w : info.windows) {
        Json preset;
        preset["name"] = w.name;
        preset["centre"] = w.centre;
        preset["width"] = w.width;
        windows.push_back(std::move(preset));
    }
    doc["window_presets"] = std::move(windows);
    doc["resampled"] = info.resampled;
    doc["outside_body_voxels"] = info.outsideBodyVoxels;
    if (!info.preset.empty()) doc["preset"] = info.preset;
    Json::Array warnings;
    for (const std::string& w : info.warnings) warnings.emplace_back(w);
    doc["warnings"] = std::move(warnings);
    doc["source"]["kind"] = info.sourceKind;
    doc["source"]["path"] = info.source;
    doc["source"]["files"] = info.sourceFiles;
    doc["volume"]["file"] = kVolumeRawName;
    doc["volume"]["format"] = "int16le";
    doc["volume"]["bytes"] = volume.voxels().size_bytes();
    doc["volume"]["checksum"] = checksum;
    doc["thumbnail"] = kThumbnailName;
    if (info.aneurysmCentreVoxel) {
        doc["aneurysm"]["centre_voxel"] = vec3(*info.aneurysmCentreVoxel);
        if (info.aneurysmRadiusMm) doc["aneurysm"]["radius_mm"] = *info.aneurysmRadiusMm;
    }
    if (info.defaultFocus) {
        doc["default_focus"]["centre_mm"] = vec3(info.defaultFocus->centreMm);
        doc["default_focus"]["half_size_mm"] = vec3(info.defaultFocus->halfSizeMm);
    }
    return doc;
}

Result<CaseDestination> checkCaseDestination(const fs::path& caseDir, const WriteCaseOptions& options) {
    std::error_code ec;
    const fs::path target = fs::absolute(caseDir, ec).lexically_normal();
    if (ec) return Error{format("Cannot write the case '{}': {}.", caseDir.string(), ec.message())};
    CaseDestination d;
    d.name = target.filename().empty() ? target.parent_path().filename() : target.filename();
    d.parent = target.filename().empty() ? target.parent_path().parent_path() : target.parent_path();
    if (!fs::is_directory(d.parent, ec)) {
        return Error{
            format("Cannot write the case '{}': the folder '{}' does not exist.", caseDir.string(), d.parent.string())};
    }
    if (::access(d.parent.c_str(), W_OK | X_OK) != 0) {
        return Error{format("Cannot write the case '{}': the folder '{}' is not writable ({}).", caseDir.string(),
                            d.parent.string(), std::strerror(errno))};
    }
    d.finalPath = d.parent / d.name;
    d.exists = fs::exists(d.finalPath, ec);
    if (d.exists && !options.replace) {
        return Error{
            format("'{}' already exists; choose another case folder or replace it (--force).", d.finalPath.string())};
    }
    if (d.exists && !fs::exists(d.finalPath / kCaseJsonName, ec) && !fs::is_empty(d.finalPath, ec)) {
        return Error{format("'{}' exists and is not a case folder; it is left alone.", d.finalPath.string())};
    }
    return d;
}

Result<Json> writeCase(const fs::path& caseDir, const Volume& volume, const CaseInfo& info,
                       const WriteCaseOptions& options) {
    VOLFOCUS_TRY(auto destination, checkCaseDestination(caseDir, options));
    const auto& [parent, name, finalPath, exists] = destination;
    std::error_code ec;

    TemporaryDir tmp;
    std::string pattern = (parent / ("." + name.string() + ".tmp-XXXXXX")).string();
    if (!::mkdtemp(pattern.data())) {
        return Error{format("Cannot write the case '{}': cannot create a folder in '{}': {}.", caseDir.string(),
                            parent.string(), std::strerror(errno))};
    }
    tmp.path = pattern;

    const auto bytes = volumeBytes(volume);
    const std::string checksum = volumeChecksum(bytes);
    // volume.raw needs no name of its own to be atomic: the folder is
    // renamed into the library only once everything in it is on disk.
    const fs::path rawPath = tmp.path / kVolumeRawName;
    OpenFile raw{::open(rawPath.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600)};
    if (raw.fd < 0) return Error{format("Cannot create '{}': {}.", rawPath.string(), std::strerror(errno))};
    CaseInfo completed = info;
    std::optional<Result<void>> worked;
    {
        std::jthread beside;
        if (options.whileFlushing && options.besideTheWrite)
            beside = std::jthread([&] { worked = guarded(options.whileFlushing, completed); });
        const Result<void> wrote = writeAll(raw.fd, bytes, rawPath);
        // Start the writeback now, so that the disk works while the caller's
        // work and the thumbnail run; the fsync after them then waits for less.
        if (wrote) (void)::sync_file_range(raw.fd, 0, 0, SYNC_FILE_RANGE_WRITE);
        if (beside.joinable()) beside.join();
        VOLFOCUS_TRY(wrote);
    }
    if (options.whileFlushing && !worked) worked = guarded(options.whileFlushing, completed);
    if (worked) VOLFOCUS_TRY(*worked);
    const glm::ivec3 n = volume.dimensions();
    double position = 0.5;
    if (completed.aneurysmCentreVoxel) position = (completed.aneurysmCentreVoxel->z + 0.5) / n.z;
    const Image thumb =
        renderThumbnail(volume, SliceOrientation::Axial, position, thumbnailWindow(volume, completed), kThumbnailSide);
    VOLFOCUS_TRY(writePng(tmp.path / kThumbnailName, thumb));
    if (::fsync(raw.fd) != 0)
        return Error{format("Cannot flush '{}' to disk: {}.", rawPath.string(), std::strerror(errno))};

    Json doc = caseJson(volume, completed, checksum);
    VOLFOCUS_TRY(writeFileAtomically(tmp.path / kCaseJsonName, doc.dump()));
    // mkdtemp and mkstemp make private files; a case is read by the kiosk's
    // own user, so it is world-readable like any other installed data.
    fs::permissions(tmp.path,
                    fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec | fs::perms::others_read |
                        fs::perms::others_exec,
                    ec);
    for (const char* file : {kVolumeRawName, kThumbnailName, kCaseJsonName}) {
        fs::permissions(tmp.path / file,
                        fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read | fs::perms::others_read,
                        ec);
    }
    VOLFOCUS_TRY(syncDirectory(tmp.path));

    TemporaryDir old;
    if (exists) {
        std::string oldPattern = (parent / ("." + name.string() + ".old-XXXXXX")).string();
        if (!::mkdtemp(oldPattern.data()) || ::rename(finalPath.c_str(), oldPattern.c_str()) != 0) {
            return Error{format("Cannot move the old case '{}' aside: {}.", finalPath.string(), std::strerror(errno))};
        }
        old.path = oldPattern;
    }
    if (::rename(tmp.path.c_str(), finalPath.c_str()) != 0) {
        const std::string why = std::strerror(errno);
        if (!old.path.empty() && ::rename(old.path.c_str(), finalPath.c_str()) == 0) old.path.clear();
        return Error{format("Cannot move the new case into '{}': {}.", finalPath.string(), why)};
    }
    tmp.path.clear();
    VOLFOCUS_TRY(syncDirectory(parent));
    return doc;
}

}  // namespace volfocus::io
