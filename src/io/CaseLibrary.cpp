#include "io/CaseLibrary.h"

#include "core/AtomicFile.h"
#include "core/Format.h"
#include "io/CaseFile.h"
#include "io/Checksum.h"
#include "io/Json.h"
#include "io/MappedFile.h"
#include "io/SnapshotFile.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>

namespace volfocus::io {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kMaxCaseJsonBytes = 1 << 20;

// Reads the fields of case.json, each missing or mistyped one a sentence.
class CaseReader {
public:
    CaseReader(const Json& doc, std::string source) : doc_(doc), source_(std::move(source)) {}

    const std::string& problem() const { return problem_; }
    bool ok() const { return problem_.empty(); }

    const Json* at(std::string_view path) const {
        const Json* node = &doc_;
        std::size_t start = 0;
        while (node && start <= path.size()) {
            const std::size_t dot = path.find('.', start);
            node = node->find(path.substr(start, dot == std::string_view::npos ? std::string_view::npos : dot - start));
            if (dot == std::string_view::npos) break;
            start = dot + 1;
        }
        return node;
    }

    std::string text(std::string_view path) {
        const Json* v = at(path);
        if (v && v->isString()) return v->asString();
        if (v && !v->isNull()) fail(format("'{}' is not a string", path));
        return {};
    }

    double number(std::string_view path, bool required = true) {
        const Json* v = at(path);
        if (v && v->isNumber()) return v->asNumber();
        if (required || (v && !v->isNull())) fail(format("'{}' is missing or not a number", path));
        return 0.0;
    }

    std::vector<double> numbers(std::string_view path, std::size_t count, const Json* node = nullptr) {
        const Json* v = node ? node : at(path);
        std::vector<double> out;
        if (v && v->isArray() && v->asArray().size() == count) {
            for (const Json& e : v->asArray()) {
                if (!e.isNumber()) break;
                out.push_back(e.asNumber());
            }
        }
        if (out.size() != count) {
            fail(format("'{}' is not a list of {} numbers", path, count));
            out.assign(count, 0.0);
        }
        return out;
    }

    void fail(const std::string& what) {
        if (problem_.empty()) problem_ = format("'{}' is not a valid case description: {}.", source_, what);
    }

private:
    const Json& doc_;
    std::string source_;
    std::string problem_;
};

void readSummary(CaseSummary& s, const Json& doc, const std::string& source) {
    CaseReader r(doc, source);
    const double version = r.number("schema_version");
    if (r.ok() && version != kCaseSchemaVersion) {
        s.broken = true;
        s.problem =
            format("'{}' has schema version {}; this VolFocus reads version {}.", source, version, kCaseSchemaVersion);
        return;
    }
    const auto dims = r.numbers("dimensions", 3);
    const auto spacing = r.numbers("spacing_mm", 3);
    // Checked before the conversion to int, which is undefined for values
    // out of its range (found by tests/fuzz).
    for (int a = 0; a < 3; ++a) {
        if (dims[a] != std::floor(dims[a]) || dims[a] < 1 || dims[a] > kMaxVolumeDimension) {
            r.fail(format("'dimensions' must be whole numbers from 1 to {}", kMaxVolumeDimension));
            break;
        }
        s.geometry.dimensions[a] = static_cast<int>(dims[a]);
    }
    s.geometry.spacingMm = {spacing[0], spacing[1], spacing[2]};
    const Json* rows = r.at("voxel_to_lps");
    if (!rows || !rows->isArray() || rows->asArray().size() != 4) {
        r.fail("'voxel_to_lps' is not 4 rows of 4 numbers");
    } else {
        for (int row = 0; row < 4; ++row) {
            const auto values = r.numbers("voxel_to_lps", 4, &rows->asArray()[static_cast<std::size_t>(row)]);
            for (int c = 0; c < 4; ++c) s.geometry.voxelToLps[c][row] = values[static_cast<std::size_t>(c)];
        }
    }
    const auto range = r.numbers("hu_range", 2);
    s.huRange = {static_cast<int16_t>(std::clamp(range[0], -32768.0, 32767.0)),
                 static_cast<int16_t>(std::clamp(range[1], -32768.0, 32767.0))};
    CaseInfo& info = s.info;
    info.patientName = r.text("patient.name");
    info.patientId = r.text("patient.id");
    info.studyDate = r.text("study.date");
    info.studyDescription = r.text("study.description");
    info.studyUid = r.text("study.uid");
    info.seriesUid = r.text("series.uid");
    info.seriesDescription = r.text("series.description");
    info.modality = r.text("series.modality");
    // Absent in cases imported before issue 27: they read as empty.
    info.patientBirthDate = r.text("patient.birth_date");
    info.patientSex = r.text("patient.sex");
    info.studyTime = r.text("study.time");
    info.studyId = r.text("study.id");
    info.accessionNumber = r.text("study.accession_number");
    info.referringPhysician = r.text("study.referring_physician");
    info.frameOfReferenceUid = r.text("series.frame_of_reference_uid");
    info.sopClassUid = r.text("series.sop_class_uid");
    info.characterSet = r.text("series.character_set");
    if (const Json* uids = r.at("series.sop_instance_uids"); uids && uids->isArray()) {
        for (const Json& u : uids->asArray())
            if (u.isString()) info.sopInstanceUids.push_back(u.asString());
    }
    info.seriesNumber = static_cast<int>(std::clamp(r.number("series.number", false), -2147483648.0, 2147483647.0));
    if (const Json* resampled = r.at("resampled"); resampled && resampled->isBool()) {
        info.resampled = resampled->asBool();
    } else {
        r.fail("'resampled' is not true or false");
    }
    if (const Json* preset = r.at("preset"); preset && preset->isString()) info.preset = preset->asString();
    if (const Json* warnings = r.at("warnings"); warnings && warnings->isArray()) {
        for (const Json& w : warnings->asArray())
            if (w.isString()) info.warnings.push_back(w.asString());
    }
    if (const Json* presets = r.at("window_presets"); presets && presets->isArray()) {
        for (const Json& p : presets->asArray()) {
            const Json* centre = p.find("centre");
            const Json* width = p.find("width");
            const Json* name = p.find("name");
            if (centre && centre->isNumber() && width && width->isNumber())
                info.windows.push_back(
                    {name && name->isString() ? name->asString() : "", centre->asNumber(), width->asNumber()});
        }
    }
    info.sourceKind = r.text("source.kind");
    info.source = r.text("source.path");
    if (r.at("aneurysm.centre_voxel")) {
        const auto c = r.numbers("aneurysm.centre_voxel", 3);
        info.aneurysmCentreVoxel = glm::dvec3(c[0], c[1], c[2]);
        if (r.at("aneurysm.radius_mm")) info.aneurysmRadiusMm = r.number("aneurysm.radius_mm");
    }
    if (r.at("default_focus")) {
        const auto c = r.numbers("default_focus.centre_mm", 3);
        const auto h = r.numbers("default_focus.half_size_mm", 3);
        info.defaultFocus = FocusRegion{{c[0], c[1], c[2]}, {h[0], h[1], h[2]}};
    }
    const std::string file = r.text("volume.file");
    const std::string fmt = r.text("volume.format");
    const double bytes = r.number("volume.bytes");
    s.checksum = r.text("volume.checksum");
    if (r.ok() && file != kVolumeRawName) r.fail(format("the volume file is '{}', not '{}'", file, kVolumeRawName));
    if (r.ok() && fmt != "int16le") r.fail(format("the volume format is '{}', not 'int16le'", fmt));
    if (r.ok() && s.checksum.rfind("xxh64:", 0) != 0) r.fail("the volume checksum is not an xxh64 checksum");
    s.volumeBytes = static_cast<std::uint64_t>(std::clamp(bytes, 0.0, 1.8e19));
    if (!r.ok()) {
        s.broken = true;
        s.problem = r.problem();
        return;
    }
    if (auto valid = validateGeometry(s.geometry); !valid) {
        s.broken = true;
        s.problem = format("'{}' describes an impossible volume: {}", source, valid.error().message);
        return;
    }
    if (s.volumeBytes != s.geometry.voxelCount() * sizeof(int16_t)) {
        s.broken = true;
        s.problem = format("'{}' says the volume has {} bytes, but {} x {} x {} voxels need {}.", source, s.volumeBytes,
                           s.geometry.dimensions.x, s.geometry.dimensions.y, s.geometry.dimensions.z,
                           s.geometry.voxelCount() * sizeof(int16_t));
    }
}

bool checkVolumeFile(CaseSummary& s) {
    const fs::path raw = s.dir / kVolumeRawName;
    std::error_code ec;
    const auto size = fs::file_size(raw, ec);
    if (ec) {
        s.broken = true;
        s.problem = format("'{}' cannot be read: {}.", raw.string(), ec.message());
        return false;
    }
    if (size != s.volumeBytes) {
        s.broken = true;
        s.problem = format("'{}' has {} bytes, but case.json expects {}: the volume is truncated or replaced.",
                           raw.string(), size, s.volumeBytes);
        return false;
    }
    return true;
}

bool checkChecksum(CaseSummary& s, std::span<const std::byte> bytes) {
    const std::string actual = volumeChecksum(bytes);
    if (actual != s.checksum) {
        s.broken = true;
        s.problem = format("'{}' is damaged: its checksum is {}, but case.json records {}.",
                           (s.dir / kVolumeRawName).string(), actual, s.checksum);
        return false;
    }
    return true;
}

// The id as a log may print it: bytes outside printable ASCII as \xNN.
std::string printable(std::string_view text) {
    std::string out;
    for (const char c : text.substr(0, 2 * kMaxCaseIdBytes)) {
        const auto b = static_cast<unsigned char>(c);
        if (b >= 0x20 && b < 0x7f && c != '\\') out += c;
        else out += std::string("\\x") + "0123456789abcdef"[b >> 4] + "0123456789abcdef"[b & 15];
    }
    if (text.size() > 2 * kMaxCaseIdBytes) out += "...";
    return out;
}

}  // namespace

Result<fs::path> caseDirectory(const fs::path& library, std::string_view caseId) {
    const std::string shown = printable(caseId);
    auto refuse = [&](const std::string& why) -> Result<fs::path> {
        return Error{format("The case name \"{}\" is refused: {}; a case name is one folder of the case library "
                            "'{}'.",
                            shown, why, library.string())};
    };
    if (caseId.empty()) return refuse("it is empty");
    if (caseId.size() > kMaxCaseIdBytes)
        return refuse(format("it is {} bytes long, more than {}", caseId.size(), kMaxCaseIdBytes));
    if (caseId == "." || caseId == "..") return refuse("it names a folder outside the cases");
    if (caseId.front() == '.') return refuse("it starts with '.' (a hidden folder, such as a case being written)");
    if (caseId.find('/') != std::string_view::npos || caseId.find('\\') != std::string_view::npos)
        return refuse("it contains a path separator");
    for (const char c : caseId) {
        const auto b = static_cast<unsigned char>(c);
        if (b < 0x20 || b >= 0x7f) return refuse("it contains a character that is not printable ASCII");
    }
    if (caseId.front() == ' ' || caseId.back() == ' ') return refuse("it starts or ends with a space");
    return library / fs::path(std::string(caseId));
}

fs::path caseLibraryPath(const std::optional<fs::path>& option) {
    if (option && !option->empty()) return *option;
    if (const char* env = std::getenv(kCaseLibraryEnv); env && *env) return env;
    return kDefaultCaseLibrary;
}

CaseSummary summarizeCase(const fs::path& caseDir, bool verifyChecksum) {
    CaseSummary s;
    s.dir = caseDir;
    s.id = caseDir.filename().empty() ? caseDir.parent_path().filename().string() : caseDir.filename().string();
    const fs::path jsonPath = caseDir / kCaseJsonName;
    auto text = readFile(jsonPath, kMaxCaseJsonBytes);
    if (!text) {
        s.broken = true;
        s.problem = text.error().message;
        return s;
    }
    auto doc = parseJson(*text, jsonPath.string());
    if (!doc) {
        s.broken = true;
        s.problem = doc.error().message;
        return s;
    }
    readSummary(s, *doc, jsonPath.string());
    if (s.broken || !checkVolumeFile(s)) return s;
    std::error_code ec;
    if (fs::is_regular_file(caseDir / kThumbnailName, ec)) s.thumbnail = caseDir / kThumbnailName;
    if (verifyChecksum) {
        auto copy = MappedFile::copyOf(caseDir / kVolumeRawName, s.volumeBytes);
        if (!copy) {
            s.broken = true;
            s.problem = copy.error().message;
            return s;
        }
        checkChecksum(s, copy.value()->bytes());
    }
    return s;
}

Result<std::vector<CaseSummary>> listCases(const fs::path& library, bool verifyChecksums) {
    std::error_code ec;
    if (!fs::is_directory(library, ec)) {
        return Error{format("The case library '{}' is not a folder{}.", library.string(),
                            fs::exists(library, ec) ? "" : " (it does not exist)")};
    }
    std::vector<CaseSummary> cases;
    fs::directory_iterator it(library, ec);
    if (ec) return Error{format("Cannot read the case library '{}': {}.", library.string(), ec.message())};
    for (; it != fs::directory_iterator(); it.increment(ec)) {
        if (ec) return Error{format("Cannot read the case library '{}': {}.", library.string(), ec.message())};
        const std::string name = it->path().filename().string();
        std::error_code typeEc;
        if (name.empty() || name[0] == '.' || !it->is_directory(typeEc)) continue;
        cases.push_back(summarizeCase(it->path(), verifyChecksums));
    }
    if (ec) return Error{format("Cannot read the case library '{}': {}.", library.string(), ec.message())};
    std::sort(cases.begin(), cases.end(), [](const CaseSummary& a, const CaseSummary& b) { return a.id < b.id; });
    return cases;
}

Result<LoadedCase> loadCase(const fs::path& caseDir) {
    CaseSummary summary = summarizeCase(caseDir, false);
    if (summary.broken) return Error{format("The case '{}' is broken: {}", summary.id, summary.problem)};
    // A copy, not a mapping of the file (see the header); its checksum is
    // taken of the copy, so what is shown is what was checked.
    auto copied = MappedFile::copyOf(caseDir / kVolumeRawName, summary.volumeBytes);
    if (!copied) return Error{format("The case '{}' is broken: {}", summary.id, copied.error().message)};
    const std::shared_ptr<const MappedFile> file = std::move(copied).value();
    if (!checkChecksum(summary, file->bytes())) {
        return Error{format("The case '{}' is broken: {}", summary.id, summary.problem)};
    }
    const auto bytes = file->bytes();
    const std::span<const int16_t> voxels(reinterpret_cast<const int16_t*>(bytes.data()),
                                          bytes.size() / sizeof(int16_t));
    auto volume = Volume::wrap(summary.geometry, voxels, file);
    if (!volume) return Error{format("The case '{}' is broken: {}", summary.id, volume.error().message)};
    return LoadedCase{std::move(summary), std::move(volume).value()};
}

Result<LoadedCase> loadCase(const fs::path& library, std::string_view caseId) {
    VOLFOCUS_TRY(auto dir, caseDirectory(library, caseId));
    return loadCase(dir);
}

Result<fs::path> saveCaseSnapshot(const fs::path& caseDir, const std::string& name, const Snapshot& snapshot) {
    const bool valid = !name.empty() && name.size() <= 64 && std::all_of(name.begin(), name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_';
    });
    if (!valid) {
        return Error{format("'{}' cannot name a snapshot; use 1 to 64 letters, digits, '-' or '_'.", name)};
    }
    std::error_code ec;
    if (!fs::is_regular_file(caseDir / kCaseJsonName, ec)) {
        return Error{format("'{}' is not a case folder: it has no {}.", caseDir.string(), kCaseJsonName)};
    }
    const fs::path folder = caseDir / "snapshots";
    fs::create_directory(folder, ec);
    if (ec) return Error{format("Cannot create '{}': {}.", folder.string(), ec.message())};
    const fs::path path = folder / (name + ".sna");
    VOLFOCUS_TRY(writeSnapshotFile(path, snapshot));
    fs::permissions(
        path, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read | fs::perms::others_read, ec);
    return path;
}

std::vector<std::string> listCaseSnapshots(const fs::path& caseDir) {
    std::vector<std::string> names;
    std::error_code ec;
    fs::directory_iterator it(caseDir / "snapshots", ec);
    for (; !ec && it != fs::directory_iterator(); it.increment(ec)) {
        if (it->path().extension() == ".sna" && it->path().filename().string()[0] != '.')
            names.push_back(it->path().stem().string());
    }
    std::sort(names.begin(), names.end());
    return names;
}

}  // namespace volfocus::io
