#pragma once
// A file mapped read-only into memory for as long as the object lives.
//
// Only for files nobody changes while they are mapped. Reading a page of a
// mapping whose file was truncated (by another process, a full disk being
// cleaned up, a USB stick pulled) raises SIGBUS, which kills the process,
// and a file rewritten in place changes under the mapping even with
// MAP_PRIVATE. That is why the case library does not map volume.raw but
// reads it into memory of its own (io/CaseLibrary.h, loadCase); the
// MappedFileTest shows the SIGBUS.

#include "core/Result.h"

#include <cstddef>
#include <filesystem>
#include <memory>
#include <span>

namespace volfocus::io {

class MappedFile {
public:
    // Maps the file itself (see above for when that is safe).
    static Result<std::shared_ptr<const MappedFile>> open(const std::filesystem::path& path);
    // Copies the file's first `bytes` bytes into memory of this process
    // (a sealed memfd filled by sendfile(2); where that is refused, read(2)
    // into anonymous memory), mapped read-only: afterwards nothing the file
    // undergoes (truncation, removal, rewriting) reaches the copy. A file
    // shorter than `bytes`, or one that shrinks while it is copied, is an
    // error that names it; the copy never reads past its end.
    static Result<std::shared_ptr<const MappedFile>> copyOf(const std::filesystem::path& path, std::size_t bytes);
    ~MappedFile();
    MappedFile(const MappedFile&) = delete;
    MappedFile& operator=(const MappedFile&) = delete;

    std::span<const std::byte> bytes() const { return {data_, size_}; }

private:
    MappedFile(const std::byte* data, std::size_t size) : data_(data), size_(size) {}
    const std::byte* data_;
    std::size_t size_;
};

}  // namespace volfocus::io
