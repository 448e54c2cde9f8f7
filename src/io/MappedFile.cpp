#include "io/MappedFile.h"

#include "core/Format.h"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/sendfile.h>
#include <sys/stat.h>
#include <unistd.h>

namespace volfocus::io {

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

namespace {

// Closes a descriptor on every path.
struct Descriptor {
    int fd = -1;
    ~Descriptor() {
        if (fd >= 0) ::close(fd);
    }
};

Error truncatedWhileRead(const std::filesystem::path& path, std::size_t done, std::size_t bytes) {
    return Error{format("'{}' ended after {} of {} bytes: it is truncated or was truncated while it was read.",
                        path.string(), done, bytes)};
}

}  // namespace

Result<std::shared_ptr<const MappedFile>> MappedFile::copyOf(const std::filesystem::path& path, std::size_t bytes) {
    if (bytes == 0) return Error{format("'{}' cannot be read as an empty copy.", path.string())};
    Descriptor file{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
    if (file.fd < 0) return Error{format("Cannot open '{}': {}.", path.string(), std::strerror(errno))};

    // First choice: the kernel copies the file into a memory file of our
    // own (sendfile, no page faults in user space: about 3x faster than
    // read(2) on the machines measured), which is then sealed against any
    // change and mapped read-only.
    Descriptor memory{::memfd_create("volfocus-volume", MFD_CLOEXEC | MFD_ALLOW_SEALING)};
    if (memory.fd >= 0 && ::ftruncate(memory.fd, static_cast<off_t>(bytes)) == 0) {
        off_t offset = 0;
        std::size_t done = 0;
        bool copied = true;
        while (done < bytes) {
            const ssize_t n = ::sendfile(memory.fd, file.fd, &offset, bytes - done);
            if (n < 0 && errno == EINTR) continue;
            if (n == 0) return truncatedWhileRead(path, done, bytes);
            if (n < 0) {
                copied = false;  // a file system sendfile cannot read: read(2) below
                break;
            }
            done += static_cast<std::size_t>(n);
        }
        if (copied && ::fcntl(memory.fd, F_ADD_SEALS, F_SEAL_SHRINK | F_SEAL_GROW | F_SEAL_WRITE | F_SEAL_SEAL) == 0) {
            void* data = ::mmap(nullptr, bytes, PROT_READ, MAP_SHARED | MAP_POPULATE, memory.fd, 0);
            if (data != MAP_FAILED)
                return std::shared_ptr<const MappedFile>(new MappedFile(static_cast<const std::byte*>(data), bytes));
        }
        if (::lseek(file.fd, 0, SEEK_SET) != 0) {
            return Error{format("Cannot read '{}': {}.", path.string(), std::strerror(errno))};
        }
    }

    // Otherwise (no memfd, say under a strict seccomp filter): read(2) into
    // anonymous memory, populated in one call rather than page by page.
    void* data = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_POPULATE, -1, 0);
    if (data == MAP_FAILED) {
        return Error{
            format("Cannot reserve {} bytes of memory for '{}': {}.", bytes, path.string(), std::strerror(errno))};
    }
    // Owned from here on, so that every error path unmaps it.
    std::shared_ptr<const MappedFile> copy(new MappedFile(static_cast<const std::byte*>(data), bytes));
    auto* out = static_cast<char*>(data);
    std::size_t done = 0;
    while (done < bytes) {
        const ssize_t n = ::read(file.fd, out + done, bytes - done);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) return Error{format("Cannot read '{}': {}.", path.string(), std::strerror(errno))};
        if (n == 0) return truncatedWhileRead(path, done, bytes);
        done += static_cast<std::size_t>(n);
    }
    ::mprotect(data, bytes, PROT_READ);
    return copy;
}

MappedFile::~MappedFile() { ::munmap(const_cast<std::byte*>(data_), size_); }

}  // namespace volfocus::io
