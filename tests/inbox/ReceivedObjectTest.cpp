// The checks a received object passes before the inbox answers Success
// (src/inbox/ReceivedObject.h), on the phantom's first slice and on copies
// of it that DCMTK edits the way a broken or hostile sender would.
#include "inbox/ReceivedObject.h"
#include "TempDir.h"

#include <gtest/gtest.h>

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcfilefo.h>
#include <dcmtk/dcmdata/dcuid.h>

#include <fstream>
#include <string>
#include <variant>

namespace fs = std::filesystem;
using namespace volfocus::inbox;

namespace {

const fs::path kSlice = fs::path(VOLFOCUS_SHARED_DATA_DIR) / "dicom" / "phantom-tilt" / "I10";

std::string uidOf(const DcmTagKey& tag) {
    DcmFileFormat file;
    EXPECT_TRUE(file.loadFile(kSlice.c_str()).good());
    OFString value;
    file.getDataset()->findAndGetOFString(tag, value);
    return value.c_str();
}

struct ObjectCase {
    const char* name;
    // Writes the object received into `path`.
    void (*make)(const fs::path& path);
    bool requestSaysMr;  // the request names MR Image Storage instead of CT
    std::uint16_t status;
};

void edited(const fs::path& path, void (*edit)(DcmDataset&)) {
    DcmFileFormat file;
    ASSERT_TRUE(file.loadFile(kSlice.c_str()).good());
    edit(*file.getDataset());
    ASSERT_TRUE(file.saveFile(path.c_str(), EXS_LittleEndianExplicit).good());
}

const ObjectCase kCases[] = {
    {"wholeSlice", [](const fs::path& p) { fs::copy_file(kSlice, p); }, false, kStatusSuccess},
    {"garbage", [](const fs::path& p) { std::ofstream(p) << std::string(600, 'x'); }, false, kStatusCannotUnderstand},
    {"cutInHalf",
     [](const fs::path& p) {
         fs::copy_file(kSlice, p);
         fs::resize_file(p, fs::file_size(p) / 2);
     },
     false, kStatusCannotUnderstand},
    {"noPixelData", [](const fs::path& p) { edited(p, [](DcmDataset& d) { d.findAndDeleteElement(DCM_PixelData); }); },
     false, kStatusDataSetMismatch},
    {"fewerPixels",
     [](const fs::path& p) {
         edited(p, [](DcmDataset& d) {
             const Uint16 few[100] = {};
             d.putAndInsertUint16Array(DCM_PixelData, few, 100);
         });
     },
     false, kStatusDataSetMismatch},
    {"otherInstanceUid",
     [](const fs::path& p) { edited(p, [](DcmDataset& d) { d.putAndInsertString(DCM_SOPInstanceUID, "1.2.3.4"); }); },
     false, kStatusDataSetMismatch},
    {"noSeriesUid",
     [](const fs::path& p) { edited(p, [](DcmDataset& d) { d.findAndDeleteElement(DCM_SeriesInstanceUID); }); }, false,
     kStatusDataSetMismatch},
    {"requestSaysAnotherClass", [](const fs::path& p) { fs::copy_file(kSlice, p); }, true, kStatusDataSetMismatch},
    // DCMTK 3.6.7 throws std::out_of_range on this corrupt directory record
    // (found by the dicomstore fuzz target): refused, the inbox still running.
    {"dcmtkThrows",
     [](const fs::path& p) {
         fs::copy_file(fs::path(VOLFOCUS_SOURCE_DIR) / "tests/fuzz/regressions/dicomstore/dicomdir-record-throws.dcm",
                       p);
     },
     false, kStatusCannotUnderstand},
    // 512 x 512 x 32768 samples x 65536 frames x 32768 bits is 2^64: wrapped
    // around, it would ask for no pixels at all.
    {"pixelCountBeyond64Bits",
     [](const fs::path& p) {
         edited(p, [](DcmDataset& d) {
             d.putAndInsertUint16(DCM_SamplesPerPixel, 32768);
             d.putAndInsertUint16(DCM_BitsAllocated, 32768);
             d.putAndInsertString(DCM_NumberOfFrames, "65536");
         });
     },
     false, kStatusDataSetMismatch},
};

}  // namespace

TEST(ReceivedObjectTest, OnlyAWholeImageMatchingItsRequestIsAccepted) {
    volfocus::testing::TempDir temp;
    const std::string instance = uidOf(DCM_SOPInstanceUID);
    for (const ObjectCase& c : kCases) {
        const fs::path path = temp / (std::string(c.name) + ".dcm");
        c.make(path);
        const StoreRequest request{c.requestSaysMr ? UID_MRImageStorage : UID_CTImageStorage, instance};
        const auto checked = inspectReceivedObject(path, request);
        if (c.status == kStatusSuccess) {
            ASSERT_TRUE(std::holds_alternative<ReceivedObject>(checked))
                << c.name << ": " << std::get<StoreRefusal>(checked).reason;
            EXPECT_EQ(std::get<ReceivedObject>(checked).seriesUid, uidOf(DCM_SeriesInstanceUID));
            EXPECT_EQ(std::get<ReceivedObject>(checked).bytes, fs::file_size(kSlice));
        } else {
            ASSERT_TRUE(std::holds_alternative<StoreRefusal>(checked)) << c.name;
            EXPECT_EQ(std::get<StoreRefusal>(checked).status, c.status)
                << c.name << ": " << std::get<StoreRefusal>(checked).reason;
        }
    }
}

TEST(ReceivedObjectTest, AStorageClassThatIsNoImageIsRefused) {
    const auto checked = inspectReceivedObject(kSlice, {UID_EncapsulatedPDFStorage, uidOf(DCM_SOPInstanceUID)});
    ASSERT_TRUE(std::holds_alternative<StoreRefusal>(checked));
    EXPECT_EQ(std::get<StoreRefusal>(checked).status, kStatusSopClassNotSupported);
}
