#include "io/DicomScan.h"

#include "core/Format.h"
#include "io/DicomAttributes.h"
#include "io/DicomCodecs.h"

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dctk.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <system_error>

namespace volfocus::io {

namespace fs = std::filesystem;

namespace {

// Values larger than this stay on disk while headers are scanned.
constexpr Uint32 kHeaderReadLength = 4096;

bool getVector(DcmItem& item, const DcmTagKey& tag, double* out, int count) {
    for (int i = 0; i < count; ++i) {
        if (!dicomNumber(item, tag, out[i], static_cast<unsigned long>(i))) return false;
    }
    return true;
}

// The first item of a functional group's sequence inside `group`, if any.
DcmItem* functionalItem(DcmItem* group, const DcmTagKey& sequence) {
    if (!group) return nullptr;
    DcmItem* item = nullptr;
    return group->findAndGetSequenceItem(sequence, item, 0).good() ? item : nullptr;
}

// Geometry and rescale of one frame from `sources`, nearest first: the
// per-frame functional group, the shared one, then the top-level dataset.
void readFrameAttributes(DicomFrame& frame, std::initializer_list<DcmItem*> sources) {
    bool havePosition = false;
    bool haveOrientation = false;
    bool haveSpacing = false;
    bool haveRescale = false;
    for (DcmItem* source : sources) {
        if (!source) continue;
        double v[6];
        if (!havePosition && getVector(*source, DCM_ImagePositionPatient, v, 3)) {
            frame.position = {v[0], v[1], v[2]};
            havePosition = true;
        }
        if (!haveOrientation && getVector(*source, DCM_ImageOrientationPatient, v, 6)) {
            frame.rowDirection = {v[0], v[1], v[2]};
            frame.columnDirection = {v[3], v[4], v[5]};
            haveOrientation = true;
        }
        if (!haveSpacing && getVector(*source, DCM_PixelSpacing, v, 2)) {
            frame.pixelSpacing = {v[0], v[1]};
            haveSpacing = true;
        }
        if (!haveRescale && dicomNumber(*source, DCM_RescaleSlope, v[0]) &&
            dicomNumber(*source, DCM_RescaleIntercept, v[1])) {
            frame.rescaleSlope = v[0];
            frame.rescaleIntercept = v[1];
            haveRescale = true;
        }
    }
    frame.hasGeometry = havePosition && haveOrientation;
}

enum class FileKind { Dicom, NotDicom, Empty };

// DICOM Part 10 files carry "DICM" after a 128-byte preamble; old scanners
// wrote bare datasets that start with a group 0x0008 (or 0x0002) tag.
FileKind sniff(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    char head[132] = {};
    in.read(head, sizeof head);
    const auto got = in.gcount();
    if (got == 0) return FileKind::Empty;
    if (got >= 132 && std::string_view(head + 128, 4) == "DICM") return FileKind::Dicom;
    if (got >= 8 && (head[0] == 0x08 || head[0] == 0x02) && head[1] == 0x00) return FileKind::Dicom;
    return FileKind::NotDicom;
}

void collectFiles(const fs::path& root, std::vector<fs::path>& files, std::vector<std::string>& notes) {
    std::error_code ec;
    fs::recursive_directory_iterator it(root, fs::directory_options::skip_permission_denied, ec);
    if (ec) {
        notes.push_back(format("Cannot list '{}': {}.", root.string(), ec.message()));
        return;
    }
    for (; it != fs::recursive_directory_iterator(); it.increment(ec)) {
        if (ec) {
            notes.push_back(format("Cannot list part of '{}': {}.", root.string(), ec.message()));
            break;
        }
        std::error_code typeEc;
        if (it->is_regular_file(typeEc)) files.push_back(it->path());
    }
    std::sort(files.begin(), files.end());
}

// The files a DICOMDIR (0004,1220) refers to, as paths beside it.
Result<std::vector<fs::path>> filesOfDicomDir(const fs::path& dicomdir, DcmDataset& dataset) {
    DcmSequenceOfItems* records = nullptr;
    if (dataset.findAndGetSequence(DCM_DirectoryRecordSequence, records).bad() || !records) {
        return Error{format("'{}' is a DICOMDIR without a Directory Record Sequence (0004,1220).", dicomdir.string())};
    }
    std::vector<fs::path> files;
    const fs::path base = dicomdir.parent_path();
    for (unsigned long i = 0; i < records->card(); ++i) {
        DcmItem* record = records->getItem(i);
        OFString id;
        if (!record || record->findAndGetOFStringArray(DCM_ReferencedFileID, id).bad() || id.empty()) continue;
        // Referenced File ID components are separated by backslashes.
        fs::path file = base;
        std::stringstream parts(id.c_str());
        std::string part;
        while (std::getline(parts, part, '\\')) file /= part;
        // CDs written on other systems may differ in case: try the lower case
        // name when the exact one is missing.
        std::error_code ec;
        if (!fs::exists(file, ec)) {
            std::string lower = file.string();
            std::transform(lower.begin() + static_cast<std::ptrdiff_t>(base.string().size()), lower.end(),
                           lower.begin() + static_cast<std::ptrdiff_t>(base.string().size()),
                           [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
            // A CD copied without its folders keeps the files beside the
            // DICOMDIR under their last name.
            const fs::path flat = base / file.filename();
            if (fs::exists(lower, ec)) {
                file = lower;
            } else if (fs::exists(flat, ec)) {
                file = flat;
            }
        }
        files.push_back(file);
    }
    std::sort(files.begin(), files.end());
    files.erase(std::unique(files.begin(), files.end()), files.end());
    return files;
}

struct Scanner {
    DicomScan scan;
    std::map<std::string, std::size_t> seriesIndex;
    std::string lastSkipReason;

    void skip(const std::string& name, const std::string& reason) {
        lastSkipReason = reason;
        scan.notes.push_back(format("Skipped '{}': {}", name, reason));
    }

    DicomSeries& seriesFor(const std::string& uid, DcmDataset& ds) {
        auto it = seriesIndex.find(uid);
        if (it != seriesIndex.end()) return scan.series[it->second];
        DicomSeries s;
        s.uid = uid;
        s.number = dicomInteger(ds, DCM_SeriesNumber, 0);
        s.modality = dicomString(ds, DCM_Modality);
        s.description = dicomString(ds, DCM_SeriesDescription);
        s.patientName = dicomString(ds, DCM_PatientName);
        s.patientId = dicomString(ds, DCM_PatientID);
        s.studyDate = dicomString(ds, DCM_StudyDate);
        s.studyDescription = dicomString(ds, DCM_StudyDescription);
        s.studyUid = dicomString(ds, DCM_StudyInstanceUID);
        s.patientBirthDate = dicomString(ds, DCM_PatientBirthDate);
        s.patientSex = dicomString(ds, DCM_PatientSex);
        s.studyTime = dicomString(ds, DCM_StudyTime);
        s.studyId = dicomString(ds, DCM_StudyID);
        s.accessionNumber = dicomString(ds, DCM_AccessionNumber);
        s.referringPhysician = dicomString(ds, DCM_ReferringPhysicianName);
        s.frameOfReferenceUid = dicomString(ds, DCM_FrameOfReferenceUID);
        s.sopClassUid = dicomString(ds, DCM_SOPClassUID);
        s.characterSet = dicomString(ds, DCM_SpecificCharacterSet);
        dicomNumber(ds, DCM_SliceThickness, s.sliceThickness);
        dicomNumber(ds, DCM_SpacingBetweenSlices, s.spacingBetweenSlices);
        DcmElement* centres = nullptr;
        const unsigned long windows =
            ds.findAndGetElement(DCM_WindowCenter, centres).good() && centres ? centres->getVM() : 0;
        for (unsigned long w = 0; w < windows; ++w) {
            WindowPreset preset;
            if (!dicomNumber(ds, DCM_WindowCenter, preset.centre, w) ||
                !dicomNumber(ds, DCM_WindowWidth, preset.width, w))
                continue;
            OFString name;
            if (ds.findAndGetOFString(DCM_WindowCenterWidthExplanation, name, w).good()) preset.name = name.c_str();
            const bool duplicate = std::any_of(s.windows.begin(), s.windows.end(), [&](const WindowPreset& p) {
                return p.centre == preset.centre && p.width == preset.width;
            });
            if (!duplicate && preset.width >= 1.0) s.windows.push_back(preset);
        }
        seriesIndex.emplace(uid, scan.series.size());
        scan.series.push_back(std::move(s));
        return scan.series.back();
    }

    // DCMTK throws on some damaged files (std::out_of_range from a corrupt
    // DICOMDIR record, for one, found by tests/fuzz): such a file is skipped
    // with a note like any other unreadable one; nothing escapes the layer.
    void addFile(const fs::path& path) {
        try {
            addFileUnguarded(path);
        } catch (const std::exception& e) {
            skip(path.string(), format("DCMTK failed while reading it ({}).", e.what()));
        } catch (...) {
            skip(path.string(), "DCMTK failed while reading it.");
        }
    }

    void addFileUnguarded(const fs::path& path) {
        ++scan.filesExamined;
        const std::string name = path.string();
        switch (sniff(path)) {
        case FileKind::Empty: skip(name, "the file is empty."); return;
        case FileKind::NotDicom: skip(name, "it is not a DICOM file."); return;
        case FileKind::Dicom: break;
        }
        DcmFileFormat file;
        const OFCondition loaded = file.loadFile(name.c_str(), EXS_Unknown, EGL_noChange, kHeaderReadLength);
        DcmDataset& ds = *file.getDataset();
        const std::string seriesUid = dicomString(ds, DCM_SeriesInstanceUID);
        if (loaded.bad()) {
            const std::string why = format("the file is truncated or damaged (DCMTK: {}).", loaded.text());
            if (!seriesUid.empty() && ds.tagExists(DCM_Rows)) {
                seriesFor(seriesUid, ds).damaged.push_back(format("'{}': {}", name, why));
            }
            skip(name, why);
            return;
        }
        if (!ds.tagExists(DCM_PixelData)) {
            const std::string sopClass = dicomString(*file.getMetaInfo(), DCM_MediaStorageSOPClassUID);
            const char* what =
                sopClass == UID_MediaStorageDirectoryStorage ? "a DICOM directory" : "a DICOM file without pixel data";
            skip(name, format("it is {}, not an image.", what));
            return;
        }
        if (seriesUid.empty()) {
            skip(name, "it has no Series Instance UID (0020,000E).");
            return;
        }
        DicomPixelFormat fmt;
        fmt.rows = dicomInteger(ds, DCM_Rows, 0);
        fmt.columns = dicomInteger(ds, DCM_Columns, 0);
        fmt.samplesPerPixel = dicomInteger(ds, DCM_SamplesPerPixel, 1);
        fmt.bitsAllocated = dicomInteger(ds, DCM_BitsAllocated, 16);
        fmt.bitsStored = dicomInteger(ds, DCM_BitsStored, fmt.bitsAllocated);
        fmt.highBit = dicomInteger(ds, DCM_HighBit, fmt.bitsStored - 1);
        fmt.pixelRepresentation = dicomInteger(ds, DCM_PixelRepresentation, 0);
        fmt.photometric = dicomString(ds, DCM_PhotometricInterpretation);
        // DCMTK reads the dataset of a syntax it does not know (HTJ2K) as
        // whichever uncompressed one its bytes resemble; the meta header's
        // (0002,0010) then names the real one.
        fmt.transferSyntaxUid = DcmXfer(ds.getOriginalXfer()).getXferID();
        const std::string declared = dicomString(*file.getMetaInfo(), DCM_TransferSyntaxUID);
        if (!declared.empty() && DcmXfer(declared.c_str()).getXfer() == EXS_Unknown) fmt.transferSyntaxUid = declared;
        fmt.transferSyntaxName = transferSyntaxName(fmt.transferSyntaxUid);

        DicomSeries& series = seriesFor(seriesUid, ds);
        if (series.files.empty()) series.format = fmt;
        series.files.emplace_back(path, fmt);

        const int frames = std::max(1, dicomInteger(ds, DCM_NumberOfFrames, 1));
        DcmItem* shared = nullptr;
        ds.findAndGetSequenceItem(DCM_SharedFunctionalGroupsSequence, shared, 0);
        for (int f = 0; f < frames; ++f) {
            DicomFrame frame;
            frame.file = path;
            frame.frame = f;
            frame.sopInstanceUid = dicomString(ds, DCM_SOPInstanceUID);
            frame.instanceNumber = dicomInteger(ds, DCM_InstanceNumber, 0);
            DcmItem* perFrame = nullptr;
            if (frames > 1) ds.findAndGetSequenceItem(DCM_PerFrameFunctionalGroupsSequence, perFrame, f);
            // Enhanced multi-frame images keep geometry in functional groups
            // (PS3.3 C.7.6.16): plane position per frame, orientation and
            // pixel measures usually shared.
            readFrameAttributes(frame, {functionalItem(perFrame, DCM_PlanePositionSequence),
                                        functionalItem(perFrame, DCM_PlaneOrientationSequence),
                                        functionalItem(perFrame, DCM_PixelMeasuresSequence),
                                        functionalItem(perFrame, DCM_PixelValueTransformationSequence),
                                        functionalItem(shared, DCM_PlaneOrientationSequence),
                                        functionalItem(shared, DCM_PixelMeasuresSequence),
                                        functionalItem(shared, DCM_PixelValueTransformationSequence), &ds});
            if (frames > 1 && !functionalItem(perFrame, DCM_PlanePositionSequence)) {
                // A classic multi-frame file has one position for all
                // frames; import spaces the frames by the slice spacing.
                frame.hasGeometry = false;
            }
            series.frames.push_back(std::move(frame));
        }
    }
};

std::string seriesLabel(const DicomSeries& s) {
    return format("series {} ({}{}{})", s.number, s.modality.empty() ? "?" : s.modality,
                  s.description.empty() ? "" : ", ", s.description);
}

}  // namespace

namespace {
Result<DicomScan> scanDicomUnguarded(const fs::path& source);
}  // namespace

Result<DicomScan> scanDicom(const fs::path& source) {
    try {
        return scanDicomUnguarded(source);
    } catch (const std::exception& e) {
        return Error{format("Reading '{}' failed inside DCMTK: {}.", source.string(), e.what())};
    } catch (...) {
        return Error{format("Reading '{}' failed inside DCMTK.", source.string())};
    }
}

namespace {
Result<DicomScan> scanDicomUnguarded(const fs::path& source) {
    ensureDicomCodecs();
    std::error_code ec;
    const fs::file_status status = fs::status(source, ec);
    if (ec || !fs::exists(status)) {
        return Error{format("'{}' does not exist.", source.string())};
    }
    Scanner scanner;
    std::vector<fs::path> files;
    bool singleFile = false;
    if (fs::is_directory(status)) {
        collectFiles(source, files, scanner.scan.notes);
    } else {
        // A DICOMDIR names its images; any other file is imported alone.
        DcmFileFormat probe;
        if (sniff(source) == FileKind::Dicom &&
            probe.loadFile(source.string().c_str(), EXS_Unknown, EGL_noChange, kHeaderReadLength).good() &&
            dicomString(*probe.getMetaInfo(), DCM_MediaStorageSOPClassUID) == UID_MediaStorageDirectoryStorage) {
            VOLFOCUS_TRY(auto listed, filesOfDicomDir(source, *probe.getDataset()));
            files = std::move(listed);
            if (files.empty()) {
                return Error{format("The DICOMDIR '{}' refers to no files.", source.string())};
            }
        } else {
            files.push_back(source);
            singleFile = true;
        }
    }
    std::size_t missing = 0;
    for (const fs::path& file : files) {
        std::error_code exists;
        if (!fs::exists(file, exists)) {
            scanner.skip(file.string(), "the DICOMDIR refers to it, but it is missing.");
            ++missing;
            continue;
        }
        scanner.addFile(file);
    }
    if (missing > 0 && missing == files.size()) {
        return Error{format("The DICOMDIR '{}' refers to {} files, and none of them exists beside it.", source.string(),
                            missing)};
    }
    for (DicomSeries& s : scanner.scan.series) {
        std::sort(s.files.begin(), s.files.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    }
    // A series whose every file was damaged has no frames.
    std::erase_if(scanner.scan.series, [](const DicomSeries& s) { return s.frames.empty(); });
    if (singleFile && scanner.scan.series.empty()) {
        return Error{format("Cannot import '{}': {}", source.string(), scanner.lastSkipReason)};
    }
    return std::move(scanner.scan);
}
}  // namespace

Result<const DicomSeries*> chooseSeries(const DicomScan& scan, const std::optional<std::string>& choice,
                                        std::vector<std::string>& notes) {
    if (scan.series.empty()) {
        std::string why = format("No DICOM images were found among {} files.", scan.filesExamined);
        for (std::size_t i = 0; i < scan.notes.size() && i < 5; ++i) why += " " + scan.notes[i];
        if (scan.notes.size() > 5) why += format(" ({} more files skipped.)", scan.notes.size() - 5);
        return Error{why};
    }
    if (choice) {
        for (const DicomSeries& s : scan.series) {
            if (s.uid == *choice || std::to_string(s.number) == *choice) {
                const auto sameNumber = std::count_if(scan.series.begin(), scan.series.end(),
                                                      [&](const DicomSeries& t) { return t.number == s.number; });
                if (s.uid != *choice && sameNumber > 1) {
                    return Error{format("{} series have the number {}; choose one by its UID (see --list).", sameNumber,
                                        s.number)};
                }
                return &s;
            }
        }
        return Error{format("There is no series '{}' here; the series are:\n{}", *choice, describeSeries(scan))};
    }
    if (scan.series.size() == 1) return &scan.series.front();
    const bool anyCt =
        std::any_of(scan.series.begin(), scan.series.end(), [](const DicomSeries& s) { return s.modality == "CT"; });
    const DicomSeries* best = nullptr;
    bool tie = false;
    for (const DicomSeries& s : scan.series) {
        if (anyCt && s.modality != "CT") continue;
        if (!best || s.frames.size() > best->frames.size()) {
            best = &s;
            tie = false;
        } else if (s.frames.size() == best->frames.size()) {
            tie = true;
        }
    }
    if (tie) {
        return Error{format("There are {} image series here and no single largest one; choose one with "
                            "--series:\n{}",
                            scan.series.size(), describeSeries(scan))};
    }
    notes.push_back(format("There are {} image series here; imported the largest {}series, {} with {} "
                           "slices (choose another with --series).",
                           scan.series.size(), anyCt ? "CT " : "", seriesLabel(*best), best->frames.size()));
    return best;
}

std::string describeSeries(const DicomScan& scan) {
    std::string out;
    for (const DicomSeries& s : scan.series) {
        out += format("{}\t{}\t{}\t{} slices\t{} x {}\t{}\n", s.number, s.modality.empty() ? "?" : s.modality,
                      s.description.empty() ? "-" : s.description, s.frames.size(), s.format.columns, s.format.rows,
                      s.uid);
    }
    return out;
}

}  // namespace volfocus::io
