#pragma once
// The checks an object brought by a C-STORE passes before the inbox answers
// Success (PS3.4 B.2.3). Anything that could not become a slice of a case is
// refused here, so that nothing of it reaches the spool's series, let alone
// the library: a data set that does not parse, one whose SOP Class or SOP
// Instance UID differs from the request's (PS3.7 9.1.1: Affected SOP Class
// and Instance UID), a storage class the inbox does not take, an object
// without Pixel Data (7FE0,0010) or whose native pixels are fewer than its
// Rows, Columns, Samples, Bits Allocated and Number of Frames promise.

#include <cstdint>
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

namespace volfocus::inbox {

// PS3.4 Annex B.2.3 and PS3.7 Annex C: the C-STORE statuses the inbox sends.
inline constexpr std::uint16_t kStatusSuccess = 0x0000;
inline constexpr std::uint16_t kStatusSopClassNotSupported = 0x0122;  // Refused: SOP Class Not Supported
inline constexpr std::uint16_t kStatusOutOfResources = 0xA700;        // Refused: Out of Resources
inline constexpr std::uint16_t kStatusDataSetMismatch = 0xA900;       // Error: Data Set Does Not Match SOP Class
inline constexpr std::uint16_t kStatusCannotUnderstand = 0xC000;      // Error: Cannot Understand

// The storage SOP classes the inbox accepts: CT, MR and the image classes a
// CT or MR series may be exported as (PS3.4 B.5).
const std::vector<std::string>& imageStorageClasses();

struct StoreRequest {
    std::string sopClassUid;     // (0000,0002) Affected SOP Class UID
    std::string sopInstanceUid;  // (0000,1000) Affected SOP Instance UID
};

struct ReceivedObject {
    std::string seriesUid;  // (0020,000E)
    std::uint64_t bytes = 0;
};

struct StoreRefusal {
    std::uint16_t status = kStatusCannotUnderstand;
    std::string reason;  // a sentence for the log; names no patient
};

std::variant<ReceivedObject, StoreRefusal> inspectReceivedObject(const std::filesystem::path& file,
                                                                 const StoreRequest& request);

}  // namespace volfocus::inbox
