#pragma once
// The checksum case.json carries for volume.raw: XXH64 (seed 0), written as
// "xxh64:" and 16 lower-case hex digits. It catches a truncated, corrupted or
// swapped volume file at several GB/s, so it is checked on every load; it is
// not a defence against deliberate tampering.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace volfocus::io {

std::uint64_t xxh64(std::span<const std::byte> data, std::uint64_t seed = 0);

// "xxh64:0123456789abcdef"
std::string volumeChecksum(std::span<const std::byte> data);

}  // namespace volfocus::io
