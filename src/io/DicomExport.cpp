#include "io/DicomExport.h"

#include "core/Format.h"
#include "io/DicomCodecs.h"

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dctk.h>

#include <glm/geometric.hpp>

#include <cstdio>
#include <vector>

namespace volfocus::io {

namespace fs = std::filesystem;

namespace {

std::string newUid() {
    char buf[100];
    dcmGenerateUniqueIdentifier(buf, SITE_INSTANCE_UID_ROOT);
    return buf;
}

std::string decimal(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return buf;
}

std::string joined(std::initializer_list<double> values) {
    std::string out;
    for (const double v : values) {
        if (!out.empty()) out += '\\';
        out += decimal(v);
    }
    return out;
}

}  // namespace

Result<int> writeDicomSeries(const fs::path& dir, const Volume& volume, const CaseInfo& info,
                             const DicomExportOptions& options) {
    ensureDicomCodecs();
    std::error_code ec;
    if (fs::exists(dir, ec) && !fs::is_empty(dir, ec)) {
        return Error{format("Cannot export into '{}': the folder is not empty.", dir.string())};
    }
    fs::create_directories(dir, ec);
    if (ec) return Error{format("Cannot create '{}': {}.", dir.string(), ec.message())};

    const VolumeGeometry& g = volume.geometry();
    const glm::dvec3 row = glm::normalize(glm::dvec3(g.voxelToLps[0]));
    const glm::dvec3 column = glm::normalize(glm::dvec3(g.voxelToLps[1]));
    const bool ctRange = volume.huRange().min >= -1024 && volume.huRange().max <= 3071;
    const std::string studyUid = info.studyUid.empty() ? newUid() : info.studyUid;
    const std::string seriesUid = info.seriesUid.empty() ? newUid() : info.seriesUid;
    const std::string frameUid = newUid();
    const int nx = g.dimensions.x;
    const int ny = g.dimensions.y;
    const std::size_t slicePixels = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
    std::vector<Uint16> pixels(slicePixels);

    for (int k = 0; k < g.dimensions.z; ++k) {
        DcmFileFormat file;
        DcmDataset& ds = *file.getDataset();
        const glm::dvec3 position(g.voxelToLps * glm::dvec4(0.0, 0.0, k, 1.0));
        const auto put = [&](const DcmTagKey& tag, const std::string& value) {
            return ds.putAndInsertString(tag, value.c_str());
        };
        OFCondition ok = put(DCM_SOPClassUID, UID_CTImageStorage);
        ok = ok.good() ? put(DCM_SOPInstanceUID, newUid()) : ok;
        put(DCM_Modality, info.modality.empty() ? "CT" : info.modality);
        put(DCM_ImageType, "DERIVED\\SECONDARY\\AXIAL");
        put(DCM_PatientName, info.patientName);
        put(DCM_PatientID, info.patientId);
        put(DCM_StudyDate, info.studyDate);
        put(DCM_StudyDescription, info.studyDescription);
        put(DCM_SeriesDescription, info.seriesDescription);
        put(DCM_StudyInstanceUID, studyUid);
        put(DCM_SeriesInstanceUID, seriesUid);
        put(DCM_FrameOfReferenceUID, frameUid);
        put(DCM_SeriesNumber, std::to_string(info.seriesNumber));
        put(DCM_InstanceNumber, std::to_string(k + 1));
        put(DCM_ImagePositionPatient, joined({position.x, position.y, position.z}));
        put(DCM_ImageOrientationPatient, joined({row.x, row.y, row.z, column.x, column.y, column.z}));
        // (0028,0030) lists the spacing between rows first, then between columns.
        put(DCM_PixelSpacing, joined({g.spacingMm.y, g.spacingMm.x}));
        put(DCM_SliceThickness, decimal(g.spacingMm.z));
        put(DCM_PhotometricInterpretation, "MONOCHROME2");
        ds.putAndInsertUint16(DCM_SamplesPerPixel, 1);
        ds.putAndInsertUint16(DCM_Rows, static_cast<Uint16>(ny));
        ds.putAndInsertUint16(DCM_Columns, static_cast<Uint16>(nx));
        ds.putAndInsertUint16(DCM_BitsAllocated, 16);
        ds.putAndInsertUint16(DCM_BitsStored, ctRange ? 12 : 16);
        ds.putAndInsertUint16(DCM_HighBit, ctRange ? 11 : 15);
        ds.putAndInsertUint16(DCM_PixelRepresentation, ctRange ? 0 : 1);
        put(DCM_RescaleIntercept, ctRange ? "-1024" : "0");
        put(DCM_RescaleSlope, "1");
        put(DCM_RescaleType, "HU");
        if (!info.windows.empty()) {
            put(DCM_WindowCenter, decimal(info.windows.front().centre));
            put(DCM_WindowWidth, decimal(info.windows.front().width));
        }
        const int16_t* src = volume.voxels().data() + static_cast<std::size_t>(k) * slicePixels;
        for (std::size_t p = 0; p < slicePixels; ++p) {
            pixels[p] = ctRange ? static_cast<Uint16>(src[p] + 1024) : static_cast<Uint16>(src[p]);
        }
        ok = ok.good()
                 ? ds.putAndInsertUint16Array(DCM_PixelData, pixels.data(), static_cast<unsigned long>(slicePixels))
                 : ok;
        // Saved under a temporary name and renamed, so that no half file is
        // ever taken for a slice.
        const fs::path path = dir / (options.prefix + std::to_string(k + 1));
        const fs::path tmp = dir / ("." + path.filename().string() + ".tmp");
        ok = ok.good() ? file.saveFile(tmp.string().c_str(), EXS_LittleEndianExplicit) : ok;
        if (ok.good()) {
            fs::rename(tmp, path, ec);
            if (ec) return Error{format("Cannot write '{}': {}.", path.string(), ec.message())};
        } else {
            fs::remove(tmp, ec);
            return Error{format("Cannot write '{}': {}.", path.string(), ok.text())};
        }
    }
    return g.dimensions.z;
}

}  // namespace volfocus::io
