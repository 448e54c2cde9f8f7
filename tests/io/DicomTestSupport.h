#pragma once
// Helpers for the DICOM tests: the shared test data, reading a DICOM file's
// raw pixel words independently of the importer, editing an attribute with
// DCMTK, writing a series slice by slice, and running the volfocus-import
// binary.

#include "TempDir.h"
#include "io/DicomImport.h"
#include "io/DicomScan.h"

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dctk.h>

#include <gtest/gtest.h>

#include <glm/vec3.hpp>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

namespace volfocus::testing {

inline std::filesystem::path dicomData(const std::string& relative) {
    return std::filesystem::path(VOLFOCUS_SHARED_DATA_DIR) / "dicom" / relative;
}

// The last `count` little-endian words of a file: the pixel data of an
// uncompressed little-endian DICOM file whose pixel data element comes last.
// The series scanDicom finds in `source` (chooseSeries' pick), imported.
inline Result<io::ImportedCase> importFolder(const std::filesystem::path& source) {
    auto scan = io::scanDicom(source);
    if (!scan) return scan.error();
    std::vector<std::string> notes;
    auto series = io::chooseSeries(*scan, std::nullopt, notes);
    if (!series) return series.error();
    return io::importDicomSeries(*series.value());
}

inline std::vector<std::uint16_t> trailingWords(const std::filesystem::path& file, std::size_t count) {
    std::ifstream in(file, std::ios::binary | std::ios::ate);
    const auto size = static_cast<std::size_t>(in.tellg());
    std::vector<std::uint16_t> words(count);
    in.seekg(static_cast<std::streamoff>(size - 2 * count));
    std::vector<unsigned char> bytes(2 * count);
    in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    for (std::size_t i = 0; i < count; ++i)
        words[i] = static_cast<std::uint16_t>(bytes[2 * i] | (bytes[2 * i + 1] << 8));
    return words;
}

// Sets one string attribute of a DICOM file in place (through a temporary
// copy, so a failed edit leaves the file as it was).
inline void editDicom(const std::filesystem::path& file, const DcmTagKey& tag, const std::string& value) {
    DcmFileFormat ff;
    ASSERT_TRUE(ff.loadFile(file.string().c_str()).good()) << file;
    ASSERT_TRUE(ff.getDataset()->putAndInsertString(tag, value.c_str()).good());
    const std::string tmp = file.string() + ".edit";
    ASSERT_TRUE(ff.saveFile(tmp.c_str(), EXS_LittleEndianExplicit).good());
    std::filesystem::rename(tmp, file);
}

inline void editDicomUint16(const std::filesystem::path& file, const DcmTagKey& tag, std::uint16_t value) {
    DcmFileFormat ff;
    ASSERT_TRUE(ff.loadFile(file.string().c_str()).good()) << file;
    ASSERT_TRUE(ff.getDataset()->putAndInsertUint16(tag, value).good());
    const std::string tmp = file.string() + ".edit";
    ASSERT_TRUE(ff.saveFile(tmp.c_str(), EXS_LittleEndianExplicit).good());
    std::filesystem::rename(tmp, file);
}

// A copy of `source` whose meta header (0002,0010) names `uid`, the dataset
// left as it is: how a file of a syntax DCMTK 3.6.7 cannot write (HTJ2K)
// is made from one it can (JPEG 2000 with the same codestream).
inline void relabelTransferSyntax(const std::filesystem::path& source, const std::filesystem::path& target,
                                  const std::string& uid) {
    DcmFileFormat ff;
    ASSERT_TRUE(ff.loadFile(source.string().c_str()).good()) << source;
    DcmMetaInfo& meta = *ff.getMetaInfo();
    ASSERT_TRUE(meta.putAndInsertString(DCM_TransferSyntaxUID, uid.c_str()).good());
    // (0002,0000) counts the bytes of the meta elements after it (PS3.10 7.1).
    Uint32 length = 0;
    for (unsigned long i = 0; i < meta.card(); ++i) {
        DcmElement* element = meta.getElement(i);
        if (element->getTag() != DCM_FileMetaInformationGroupLength)
            length += element->calcElementLength(EXS_LittleEndianExplicit, EET_ExplicitLength);
    }
    ASSERT_TRUE(meta.putAndInsertUint32(DCM_FileMetaInformationGroupLength, length).good());
    ASSERT_TRUE(ff.saveFile(target.string().c_str(), EXS_Unknown, EET_UndefinedLength, EGL_recalcGL, EPD_noChange, 0, 0,
                            EWM_dontUpdateMeta)
                    .good())
        << target;
}

// A CT series as a scanner writes it, one CT Image Storage file per slice
// (IM1, IM2, ... in scan order): each slice's Image Position (Patient)
// (0020,0032) and Slice Thickness (0018,0050) given, so that spacing and
// tilt are whatever a test needs.
struct SliceSeries {
    std::vector<glm::dvec3> positions;
    std::vector<double> thicknessMm;  // one per slice
    glm::dvec3 row{1, 0, 0};          // Image Orientation (Patient) (0020,0037)
    glm::dvec3 column{0, 1, 0};
    double pixelMm = 1.0;
    int columns = 16;
    int rows = 24;
    std::function<int(int slice, int column, int row)> hu;  // stored as is: 16-bit signed, no rescale
};

inline std::string decimalStrings(std::initializer_list<double> values) {
    std::string out;
    char buf[32];
    for (const double v : values) {
        std::snprintf(buf, sizeof buf, "%.10g", v);
        out += (out.empty() ? "" : "\\") + std::string(buf);
    }
    return out;
}

inline void writeSliceSeries(const std::filesystem::path& dir, const SliceSeries& series) {
    std::filesystem::create_directories(dir);
    for (std::size_t k = 0; k < series.positions.size(); ++k) {
        DcmFileFormat file;
        DcmDataset& ds = *file.getDataset();
        const auto put = [&](const DcmTagKey& tag, const std::string& value) {
            ASSERT_TRUE(ds.putAndInsertString(tag, value.c_str()).good());
        };
        const glm::dvec3& p = series.positions[k];
        put(DCM_SOPClassUID, UID_CTImageStorage);
        put(DCM_SOPInstanceUID, "1.2.826.0.1.3680043.10.1234.7." + std::to_string(k + 1));
        put(DCM_SeriesInstanceUID, "1.2.826.0.1.3680043.10.1234.7");
        put(DCM_StudyInstanceUID, "1.2.826.0.1.3680043.10.1234.8");
        put(DCM_Modality, "CT");
        put(DCM_SeriesNumber, "3");
        put(DCM_InstanceNumber, std::to_string(k + 1));
        put(DCM_ImagePositionPatient, decimalStrings({p.x, p.y, p.z}));
        put(DCM_ImageOrientationPatient, decimalStrings({series.row.x, series.row.y, series.row.z, series.column.x,
                                                         series.column.y, series.column.z}));
        put(DCM_PixelSpacing, decimalStrings({series.pixelMm, series.pixelMm}));
        put(DCM_SliceThickness, decimalStrings({series.thicknessMm.at(k)}));
        put(DCM_PhotometricInterpretation, "MONOCHROME2");
        put(DCM_RescaleIntercept, "0");
        put(DCM_RescaleSlope, "1");
        ds.putAndInsertUint16(DCM_SamplesPerPixel, 1);
        ds.putAndInsertUint16(DCM_Rows, static_cast<Uint16>(series.rows));
        ds.putAndInsertUint16(DCM_Columns, static_cast<Uint16>(series.columns));
        ds.putAndInsertUint16(DCM_BitsAllocated, 16);
        ds.putAndInsertUint16(DCM_BitsStored, 16);
        ds.putAndInsertUint16(DCM_HighBit, 15);
        ds.putAndInsertUint16(DCM_PixelRepresentation, 1);
        std::vector<Uint16> pixels;
        for (int j = 0; j < series.rows; ++j)
            for (int i = 0; i < series.columns; ++i)
                pixels.push_back(static_cast<Uint16>(static_cast<std::int16_t>(series.hu(static_cast<int>(k), i, j))));
        ASSERT_TRUE(
            ds.putAndInsertUint16Array(DCM_PixelData, pixels.data(), static_cast<unsigned long>(pixels.size())).good());
        const std::string name = (dir / ("IM" + std::to_string(k + 1))).string();
        ASSERT_TRUE(file.saveFile(name.c_str(), EXS_LittleEndianExplicit).good()) << name;
    }
}

struct CommandResult {
    int exitCode = -1;
    std::string out;
    std::string err;
};

inline std::string quoted(const std::string& arg) {
    std::string q = "'";
    for (char c : arg) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

// Runs the real volfocus-import with `args`; stderr is captured through a
// file in `scratch`.
inline CommandResult runImport(const std::vector<std::string>& args, const TempDir& scratch) {
    std::string command = quoted(VOLFOCUS_IMPORT_EXE);
    for (const std::string& a : args) command += " " + quoted(a);
    const std::string errFile = (scratch.path() / "stderr.txt").string();
    command += " 2>" + quoted(errFile);
    CommandResult result;
    FILE* pipe = ::popen(command.c_str(), "r");
    if (!pipe) return result;
    char buf[4096];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) result.out.append(buf, n);
    const int status = ::pclose(pipe);
    result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::ifstream err(errFile);
    std::stringstream ss;
    ss << err.rdbuf();
    result.err = ss.str();
    return result;
}

}  // namespace volfocus::testing
