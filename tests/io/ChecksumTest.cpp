#include "io/Checksum.h"

#include <gtest/gtest.h>

#include <string_view>

namespace volfocus::io {
namespace {

std::span<const std::byte> bytes(std::string_view s) { return std::as_bytes(std::span(s.data(), s.size())); }

// Published XXH64 values (seed 0), covering every code path: under 4 bytes,
// the 4- and 8-byte tails, one 32-byte stripe and more.
TEST(ChecksumTest, MatchesTheReferenceXxh64) {
    struct Row {
        std::string_view input;
        std::uint64_t expected;
    };
    const Row rows[] = {
        {"", 0xef46db3751d8e999ull},
        {"a", 0xd24ec4f1a98c6e5bull},
        {"abc", 0x44bc2cf5ad770999ull},
        {"1234", 0xd8316e61d84f6ba4ull},
        {"12345678", 0xd2d02f08cf7cfd4aull},
        {"123456789012345", 0xc377d78ade001a3cull},
        {"1234567890123456789012345678901", 0x8f367cb873a5376eull},
        {"12345678901234567890123456789012", 0x40fd1aa52d98274cull},
        {"The quick brown fox jumps over the lazy dog", 0x0b242d361fda71bcull},
    };
    for (const Row& row : rows) {
        EXPECT_EQ(xxh64(bytes(row.input)), row.expected) << "'" << row.input << "'";
    }
    EXPECT_EQ(xxh64(bytes(""), 5381), 0xaf382146d5c3cacfull);
}

TEST(ChecksumTest, CaseChecksumNamesItsAlgorithmAndChangesWithOneBit) {
    std::string data(1000, 'x');
    const std::string a = volumeChecksum(bytes(data));
    EXPECT_EQ(a.rfind("xxh64:", 0), 0u);
    EXPECT_EQ(a.size(), 6u + 16u);
    data[500] = static_cast<char>(data[500] ^ 1);
    EXPECT_NE(volumeChecksum(bytes(data)), a);
}

}  // namespace
}  // namespace volfocus::io
