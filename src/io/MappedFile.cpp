#include "io/MappedFile.h"

#include "core/Format.h"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

namespace volfocus {

Result<std::shared_ptr<const MappedFile>> MappedFile::open(const std::filesystem::path& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return Error{format("Cannot open '{}': {}.", path.string(), std::strerror(errno))};
    struct stat st {};
    if (::fstat(fd, &st) != 0) {
        const std::string why = std::strerror(errno);
        ::close(fd);
        return Error{format("Cannot read '{}': {}.", path.string(), why)};
    }
    const auto size = static_cast<std::size_t>(st.st_size);
    if (size == 0) {
        ::close(fd);
        return Error{format("'{}' is empty.", path.string())};
    }
    // MAP_POPULATE reads the whole file ahead: the case is about to be
    // checksummed and uploaded, so every page is needed at once.
    void* data = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
    const int err = errno;
    ::close(fd);
    if (data == MAP_FAILED) {
        return Error{format("Cannot map '{}' into memory: {}.", path.string(), std::strerror(err))};
    }
    return std::shared_ptr<const MappedFile>(new MappedFile(static_cast<const std::byte*>(data), size));
}

Result<std::shared_ptr<const MappedFile>> MappedFile::copyOf(const std::filesystem::path& path, std::size_t bytes) {
    if (bytes == 0) return Error{format("'{}' cannot be read as an empty copy.", path.string())};
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return Error{format("Cannot open '{}': {}.", path.string(), std::strerror(errno))};
    void* memory = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_POPULATE, -1, 0);
    if (memory == MAP_FAILED) {
        const std::string why = std::strerror(errno);
        ::close(fd);
        return Error{format("Cannot reserve {} bytes of memory for '{}': {}.", bytes, path.string(), why)};
    }
    // Owned from here on, so that every error path unmaps it.
    std::shared_ptr<const MappedFile> copy(new MappedFile(static_cast<const std::byte*>(memory), bytes));
    auto* data = static_cast<char*>(memory);
    std::size_t done = 0;
    while (done < bytes) {
        const ssize_t n = ::read(fd, data + done, bytes - done);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) {
            const std::string why = std::strerror(errno);
            ::close(fd);
            return Error{format("Cannot read '{}': {}.", path.string(), why)};
        }
        if (n == 0) {
            ::close(fd);
            return Error{format("'{}' ended after {} of {} bytes: it is truncated or was truncated while it was "
                                "read.",
                                path.string(), done, bytes)};
        }
        done += static_cast<std::size_t>(n);
    }
    ::close(fd);
    ::mprotect(memory, bytes, PROT_READ);
    return copy;
}

MappedFile::~MappedFile() {
    ::munmap(const_cast<std::byte*>(data_), size_);
}

} // namespace volfocus
