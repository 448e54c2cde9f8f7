#include "core/AtomicFile.h"

#include "core/Format.h"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <unistd.h>

namespace volfocus {

namespace {
std::string reason() { return std::strerror(errno); }

// Closes the descriptor and removes the temporary file unless released.
struct TemporaryFile {
    std::string path;
    int fd = -1;
    ~TemporaryFile() {
        if (fd >= 0) ::close(fd);
        if (!path.empty()) ::unlink(path.c_str());
    }
};
}  // namespace

Result<void> writeFileAtomically(const std::filesystem::path& path, std::string_view contents) {
    TemporaryFile tmp;
    tmp.path = path.string() + ".tmp-XXXXXX";
    tmp.fd = ::mkstemp(tmp.path.data());
    if (tmp.fd < 0) {
        const std::string why = reason();
        tmp.path.clear();
        return Error{format("Cannot create a temporary file beside '{}': {}.", path.string(), why)};
    }
    const char* data = contents.data();
    std::size_t left = contents.size();
    while (left > 0) {
        const ssize_t n = ::write(tmp.fd, data, left);
        if (n < 0) {
            if (errno == EINTR) continue;
            return Error{format("Cannot write '{}': {}.", path.string(), reason())};
        }
        data += n;
        left -= static_cast<std::size_t>(n);
    }
    if (::fsync(tmp.fd) != 0) {
        return Error{format("Cannot flush '{}' to disk: {}.", path.string(), reason())};
    }
    ::close(tmp.fd);
    tmp.fd = -1;
    if (::rename(tmp.path.c_str(), path.c_str()) != 0) {
        return Error{format("Cannot move the new '{}' into place: {}.", path.string(), reason())};
    }
    tmp.path.clear();
    return success();
}

Result<std::string> readFile(const std::filesystem::path& path, std::size_t maxBytes) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    if (ec) {
        return Error{format("Cannot read '{}': {}.", path.string(), ec.message())};
    }
    if (size > maxBytes) {
        return Error{
            format("'{}' is {} bytes; files of this kind are at most {} bytes.", path.string(), size, maxBytes)};
    }
    std::ifstream in(path, std::ios::binary);
    std::string contents(static_cast<std::size_t>(size), '\0');
    if (!in || !in.read(contents.data(), static_cast<std::streamsize>(size))) {
        return Error{format("Cannot read '{}'.", path.string())};
    }
    return contents;
}

}  // namespace volfocus
