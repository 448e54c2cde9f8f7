#pragma once
// Finding the images in what a hospital hands over: a folder (searched
// recursively, any file names), a DICOMDIR, or a single file. Each file's
// header is read (pixel data is left on disk), non-DICOM and non-image files
// are skipped with a note, and the image frames are grouped into series by
// Series Instance UID (0020,000E).

#include "core/Result.h"
#include "io/CaseInfo.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace volfocus::io {

// One image plane: a single-frame file or one frame of a multi-frame file.
struct DicomFrame {
    std::filesystem::path file;
    int frame = 0;  // index within the file's pixel data
    std::string sopInstanceUid;
    int instanceNumber = 0;
    bool hasGeometry = false;
    glm::dvec3 position{0.0};             // Image Position (Patient) (0020,0032), LPS mm
    glm::dvec3 rowDirection{1, 0, 0};     // first triplet of (0020,0037): along a row
    glm::dvec3 columnDirection{0, 1, 0};  // second triplet: down a column
    glm::dvec2 pixelSpacing{1.0};         // (0028,0030): [0] between rows, [1] between columns
    double rescaleSlope = 1.0;            // (0028,1053)
    double rescaleIntercept = 0.0;        // (0028,1052)
};

// What every frame of one file shares: how its pixels are stored.
struct DicomPixelFormat {
    int rows = 0;                 // (0028,0010)
    int columns = 0;              // (0028,0011)
    int samplesPerPixel = 1;      // (0028,0002)
    int bitsAllocated = 16;       // (0028,0100)
    int bitsStored = 16;          // (0028,0101)
    int highBit = 15;             // (0028,0102)
    int pixelRepresentation = 0;  // (0028,0103): 0 unsigned, 1 two's complement
    std::string photometric;      // (0028,0004)
    std::string transferSyntaxUid;
    std::string transferSyntaxName;
};

struct DicomSeries {
    std::string uid;
    int number = 0;                // Series Number (0020,0011)
    std::string modality;          // (0008,0060)
    std::string description;       // (0008,103E)
    std::string patientName;       // (0010,0010)
    std::string patientId;         // (0010,0020)
    std::string studyDate;         // (0008,0020)
    std::string studyDescription;  // (0008,1030)
    std::string studyUid;          // (0020,000D)
    // The rest of the study's identity, which results sent back to the PACS
    // copy (issue 27).
    std::string patientBirthDate;     // (0010,0030)
    std::string patientSex;           // (0010,0040)
    std::string studyTime;            // (0008,0030)
    std::string studyId;              // (0020,0010)
    std::string accessionNumber;      // (0008,0050)
    std::string referringPhysician;   // (0008,0090)
    std::string frameOfReferenceUid;  // (0020,0052)
    std::string sopClassUid;          // (0008,0016) of the series' images
    std::string characterSet;         // (0008,0005), how its names are encoded
    std::vector<WindowPreset> windows;
    double sliceThickness = 0.0;        // (0018,0050), only as a fallback
    double spacingBetweenSlices = 0.0;  // (0018,0088), only as a fallback
    DicomPixelFormat format;            // of the first file
    std::vector<DicomFrame> frames;
    // Per file, its pixel format (files may differ, which import rejects).
    std::vector<std::pair<std::filesystem::path, DicomPixelFormat>> files;
    // Files that claim to belong to this series but could not be read.
    std::vector<std::string> damaged;
};

struct DicomScan {
    std::vector<DicomSeries> series;  // image series, in order of first appearance
    std::vector<std::string> notes;   // one sentence per skipped file
    int filesExamined = 0;
};

// Reads the headers of every file under `source`.
Result<DicomScan> scanDicom(const std::filesystem::path& source);

// `choice` is a Series Instance UID or a Series Number; without one the
// largest CT series is taken (the largest series of any modality if there is
// no CT), and `notes` says so. Two equally large candidates are refused.
Result<const DicomSeries*> chooseSeries(const DicomScan& scan, const std::optional<std::string>& choice,
                                        std::vector<std::string>& notes);

// One line per series for --list: number, modality, description, slices,
// dimensions, UID.
std::string describeSeries(const DicomScan& scan);

}  // namespace volfocus::io
