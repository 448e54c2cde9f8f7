#pragma once
// Helpers for the JPEG 2000 tests: a lossless encoder over OpenJPEG's API
// (the same library the importer decodes with), the HTJ2K encoder
// ojph_compress (Debian's openjph-tools; OpenJPEG 2.5 cannot encode HTJ2K),
// and a writer of small CT series whose pixel data is either uncompressed
// or encapsulated frames (PS3.5 A.4), so that the two can be compared voxel
// by voxel.

#include "DicomTestSupport.h"

#include <dcmtk/dcmdata/dcpixel.h>
#include <dcmtk/dcmdata/dcpixseq.h>
#include <dcmtk/dcmdata/dcpxitem.h>
#include <openjpeg.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <memory>
#include <optional>

namespace volfocus::testing {

// Samples to encode: `components` planes of columns x rows values each.
struct J2kSamples {
    int columns = 0;
    int rows = 0;
    int components = 1;
    int precision = 16;
    bool isSigned = false;
    std::vector<int> values;
    int tileSide = 0;  // square tiles of this many pixels; 0: one tile
};

namespace detail {
struct OutBuffer {
    std::vector<std::uint8_t> bytes;
    std::size_t position = 0;
};
inline OPJ_SIZE_T writeOut(void* data, OPJ_SIZE_T count, void* user) {
    auto& out = *static_cast<OutBuffer*>(user);
    if (out.bytes.size() < out.position + count) out.bytes.resize(out.position + count);
    std::memcpy(out.bytes.data() + out.position, data, count);
    out.position += count;
    return count;
}
inline OPJ_OFF_T skipOut(OPJ_OFF_T count, void* user) {
    auto& out = *static_cast<OutBuffer*>(user);
    out.position += static_cast<std::size_t>(count);
    if (out.bytes.size() < out.position) out.bytes.resize(out.position);
    return count;
}
inline OPJ_BOOL seekOut(OPJ_OFF_T offset, void* user) {
    static_cast<OutBuffer*>(user)->position = static_cast<std::size_t>(offset);
    return OPJ_TRUE;
}
}  // namespace detail

// A reversible (5/3, lossless) JPEG 2000 codestream, or a JP2 file with
// OPJ_CODEC_JP2. Empty when OpenJPEG refuses.
inline std::vector<std::uint8_t> encodeJ2k(const J2kSamples& s, OPJ_CODEC_FORMAT kind = OPJ_CODEC_J2K) {
    opj_cparameters_t parameters;
    opj_set_default_encoder_parameters(&parameters);
    parameters.tcp_numlayers = 1;
    parameters.tcp_rates[0] = 0;  // no rate limit: lossless
    parameters.cp_disto_alloc = 1;
    parameters.tcp_mct = 0;
    // Each resolution level halves the image; the smallest must keep a pixel.
    const int smallest = s.tileSide > 0 ? s.tileSide : std::min(s.columns, s.rows);
    int levels = 1;
    while (levels < 6 && (smallest >> levels) > 0) ++levels;
    parameters.numresolution = levels;
    if (s.tileSide > 0) {
        parameters.tile_size_on = OPJ_TRUE;
        parameters.cp_tdx = parameters.cp_tdy = s.tileSide;
    }
    std::vector<opj_image_cmptparm_t> planes(static_cast<std::size_t>(s.components));
    for (auto& p : planes) {
        std::memset(&p, 0, sizeof p);
        p.dx = p.dy = 1;
        p.w = static_cast<OPJ_UINT32>(s.columns);
        p.h = static_cast<OPJ_UINT32>(s.rows);
        p.prec = static_cast<OPJ_UINT32>(s.precision);
        p.sgnd = s.isSigned ? 1 : 0;
    }
    std::unique_ptr<opj_image_t, void (*)(opj_image_t*)> image(
        opj_image_create(static_cast<OPJ_UINT32>(s.components), planes.data(),
                         s.components == 3 ? OPJ_CLRSPC_SRGB : OPJ_CLRSPC_GRAY),
        opj_image_destroy);
    if (!image) return {};
    image->x1 = static_cast<OPJ_UINT32>(s.columns);
    image->y1 = static_cast<OPJ_UINT32>(s.rows);
    const std::size_t plane = static_cast<std::size_t>(s.columns) * static_cast<std::size_t>(s.rows);
    for (int c = 0; c < s.components; ++c)
        for (std::size_t p = 0; p < plane; ++p) image->comps[c].data[p] = s.values.at(c * plane + p);
    std::unique_ptr<opj_codec_t, void (*)(opj_codec_t*)> codec(opj_create_compress(kind), opj_destroy_codec);
    detail::OutBuffer out;
    std::unique_ptr<opj_stream_t, void (*)(opj_stream_t*)> stream(opj_stream_create(1 << 16, OPJ_FALSE),
                                                                  opj_stream_destroy);
    opj_stream_set_user_data(stream.get(), &out, nullptr);
    opj_stream_set_write_function(stream.get(), detail::writeOut);
    opj_stream_set_skip_function(stream.get(), detail::skipOut);
    opj_stream_set_seek_function(stream.get(), detail::seekOut);
    if (!opj_setup_encoder(codec.get(), &parameters, image.get()) ||
        !opj_start_compress(codec.get(), image.get(), stream.get()) || !opj_encode(codec.get(), stream.get()) ||
        !opj_end_compress(codec.get(), stream.get()))
        return {};
    return out.bytes;
}

inline std::vector<std::uint8_t> readBytes(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    return {text.begin(), text.end()};
}

// A reversible HTJ2K codestream (ISO/IEC 15444-15) from ojph_compress, run
// on a raw file in `scratch`; empty when the tool fails.
inline std::vector<std::uint8_t> encodeHtj2k(const J2kSamples& s, const std::filesystem::path& scratch) {
    const std::filesystem::path raw = scratch / "frame.yuv";
    const std::filesystem::path coded = scratch / "frame.j2c";
    {
        // ojph_compress reads one byte per sample up to 8 bits, else two,
        // little endian.
        std::ofstream out(raw, std::ios::binary | std::ios::trunc);
        for (const int v : s.values) {
            out.put(static_cast<char>(v & 0xFF));
            if (s.precision > 8) out.put(static_cast<char>((v >> 8) & 0xFF));
        }
    }
    const std::string command = "ojph_compress -i " + quoted(raw.string()) + " -o " + quoted(coded.string()) +
                                " -dims '{" + std::to_string(s.columns) + "," + std::to_string(s.rows) +
                                "}' -num_comps 1 -signed " + (s.isSigned ? "true" : "false") + " -bit_depth " +
                                std::to_string(s.precision) + " -downsamp '{1,1}' -reversible true >/dev/null 2>&1";
    if (std::system(command.c_str()) != 0) return {};
    return readBytes(coded);
}

// A CT series of `slices` planes 2 mm apart, stored values from `value`,
// as one file per slice (IM1, IM2, ...) or one classic multi-frame file (MF).
struct StoredSeries {
    int columns = 40;
    int rows = 32;
    int slices = 3;
    int bitsAllocated = 16;
    int bitsStored = 16;
    bool isSigned = true;
    bool multiFrame = false;
    std::function<int(int slice, int column, int row)> value;

    J2kSamples samples(int slice) const {
        J2kSamples s{columns, rows, 1, bitsStored, isSigned, {}, 0};
        for (int j = 0; j < rows; ++j)
            for (int i = 0; i < columns; ++i) s.values.push_back(value(slice, i, j));
        return s;
    }
};

// How the pixel data is encapsulated: each frame's codestream, split into
// fragments of at most `fragmentKb` KiB (0: one fragment per frame), with or
// without a Basic Offset Table.
struct Encapsulation {
    std::string transferSyntax = UID_JPEG2000LosslessOnlyTransferSyntax;
    std::function<std::vector<std::uint8_t>(int slice)> frame;
    unsigned fragmentKb = 0;
    bool offsetTable = true;
};

namespace detail {
inline void putSeriesAttributes(DcmDataset& ds, const StoredSeries& series, int first, int frames) {
    const auto put = [&](const DcmTagKey& tag, const std::string& value) {
        ASSERT_TRUE(ds.putAndInsertString(tag, value.c_str()).good());
    };
    put(DCM_SOPClassUID, UID_CTImageStorage);
    put(DCM_SOPInstanceUID, "1.2.826.0.1.3680043.10.1234.9." + std::to_string(first + 1));
    put(DCM_SeriesInstanceUID, "1.2.826.0.1.3680043.10.1234.9");
    put(DCM_StudyInstanceUID, "1.2.826.0.1.3680043.10.1234.10");
    put(DCM_Modality, "CT");
    put(DCM_SeriesNumber, "4");
    put(DCM_InstanceNumber, std::to_string(first + 1));
    put(DCM_ImagePositionPatient, decimalStrings({0.0, 0.0, 2.0 * first}));
    put(DCM_ImageOrientationPatient, "1\\0\\0\\0\\1\\0");
    put(DCM_PixelSpacing, "0.5\\0.5");
    put(DCM_SliceThickness, "2");
    put(DCM_SpacingBetweenSlices, "2");
    put(DCM_PhotometricInterpretation, "MONOCHROME2");
    put(DCM_RescaleIntercept, "0");
    put(DCM_RescaleSlope, "1");
    if (frames > 1) put(DCM_NumberOfFrames, std::to_string(frames));
    ds.putAndInsertUint16(DCM_SamplesPerPixel, 1);
    ds.putAndInsertUint16(DCM_Rows, static_cast<Uint16>(series.rows));
    ds.putAndInsertUint16(DCM_Columns, static_cast<Uint16>(series.columns));
    ds.putAndInsertUint16(DCM_BitsAllocated, static_cast<Uint16>(series.bitsAllocated));
    ds.putAndInsertUint16(DCM_BitsStored, static_cast<Uint16>(series.bitsStored));
    ds.putAndInsertUint16(DCM_HighBit, static_cast<Uint16>(series.bitsStored - 1));
    ds.putAndInsertUint16(DCM_PixelRepresentation, series.isSigned ? 1 : 0);
}

inline void putUncompressed(DcmDataset& ds, const StoredSeries& series, int first, int frames) {
    std::vector<Uint16> words;
    std::vector<Uint8> bytes;
    const unsigned mask = series.bitsAllocated == 8 ? 0xFFu : 0xFFFFu;
    for (int k = first; k < first + frames; ++k)
        for (int j = 0; j < series.rows; ++j)
            for (int i = 0; i < series.columns; ++i) {
                const unsigned word = static_cast<unsigned>(series.value(k, i, j)) & mask;
                words.push_back(static_cast<Uint16>(word));
                bytes.push_back(static_cast<Uint8>(word));
            }
    if (series.bitsAllocated == 8) {
        ASSERT_TRUE(ds.putAndInsertUint8Array(DCM_PixelData, bytes.data(), bytes.size()).good());
    } else {
        ASSERT_TRUE(ds.putAndInsertUint16Array(DCM_PixelData, words.data(), words.size()).good());
    }
}

inline void putEncapsulated(DcmDataset& ds, const Encapsulation& how, int first, int frames) {
    auto* sequence = new DcmPixelSequence(DCM_PixelSequenceTag);
    auto* offsets = new DcmPixelItem(DCM_PixelItemTag);
    sequence->insert(offsets);
    DcmOffsetList list;
    for (int k = first; k < first + frames; ++k) {
        std::vector<std::uint8_t> bytes = how.frame(k);
        ASSERT_FALSE(bytes.empty()) << "no codestream for slice " << k;
        ASSERT_TRUE(
            sequence->storeCompressedFrame(list, bytes.data(), static_cast<Uint32>(bytes.size()), how.fragmentKb)
                .good());
    }
    if (how.offsetTable) {
        ASSERT_TRUE(offsets->createOffsetTable(list).good());
    }
    auto* pixelData = new DcmPixelData(DCM_PixelData);
    pixelData->putOriginalRepresentation(EXS_JPEG2000LosslessOnly, nullptr, sequence);
    ASSERT_TRUE(ds.insert(pixelData, true).good());
}
}  // namespace detail

// Writes `series` into `dir`, uncompressed when `how` is empty. A syntax
// DCMTK 3.6.7 does not know (HTJ2K) is written as JPEG 2000 and relabelled.
inline void writeStoredSeries(const std::filesystem::path& dir, const StoredSeries& series,
                              const std::optional<Encapsulation>& how) {
    std::filesystem::create_directories(dir);
    const int files = series.multiFrame ? 1 : series.slices;
    const int frames = series.multiFrame ? series.slices : 1;
    for (int f = 0; f < files; ++f) {
        DcmFileFormat file;
        DcmDataset& ds = *file.getDataset();
        detail::putSeriesAttributes(ds, series, f, frames);
        if (how) {
            detail::putEncapsulated(ds, *how, f, frames);
        } else {
            detail::putUncompressed(ds, series, f, frames);
        }
        const std::filesystem::path name = dir / (series.multiFrame ? "MF" : "IM" + std::to_string(f + 1));
        const E_TransferSyntax xfer = how ? EXS_JPEG2000LosslessOnly : EXS_LittleEndianExplicit;
        ASSERT_TRUE(file.saveFile(name.string().c_str(), xfer).good()) << name;
        if (how && how->transferSyntax != UID_JPEG2000LosslessOnlyTransferSyntax) {
            const std::filesystem::path labelled = name.string() + ".relabel";
            relabelTransferSyntax(name, labelled, how->transferSyntax);
            std::filesystem::rename(labelled, name);
        }
    }
}

}  // namespace volfocus::testing
