#pragma once
// A file mapped read-only into memory for as long as the object lives: how
// a case's volume.raw is opened without copying it.

#include "core/Result.h"

#include <cstddef>
#include <filesystem>
#include <memory>
#include <span>

namespace volfocus {

class MappedFile {
public:
    static Result<std::shared_ptr<const MappedFile>> open(const std::filesystem::path& path);
    ~MappedFile();
    MappedFile(const MappedFile&) = delete;
    MappedFile& operator=(const MappedFile&) = delete;

    std::span<const std::byte> bytes() const { return {data_, size_}; }

private:
    MappedFile(const std::byte* data, std::size_t size) : data_(data), size_(size) {}
    const std::byte* data_;
    std::size_t size_;
};

} // namespace volfocus
