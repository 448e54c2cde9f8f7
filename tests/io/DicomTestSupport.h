#pragma once
// Helpers for the DICOM tests: the shared test data, reading a DICOM file's
// raw pixel words independently of the importer, editing an attribute with
// DCMTK, and running the volfocus-import binary.

#include "TempDir.h"

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dctk.h>

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace volfocus::testing {

inline std::filesystem::path dicomData(const std::string& relative) {
    return std::filesystem::path(VOLFOCUS_SHARED_DATA_DIR) / "dicom" / relative;
}

// The last `count` little-endian words of a file: the pixel data of an
// uncompressed little-endian DICOM file whose pixel data element comes last.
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
