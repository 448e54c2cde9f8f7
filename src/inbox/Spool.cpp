#include "inbox/Spool.h"

#include "core/AtomicFile.h"
#include "core/Format.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <map>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

namespace volfocus::inbox {

namespace fs = std::filesystem;

namespace {

constexpr const char* kIncoming = "incoming";
constexpr const char* kReleased = "released";
constexpr const char* kSeries = "series";
constexpr const char* kFailed = "failed";
constexpr const char* kImporting = "importing";
constexpr const char* kLock = ".lock";
constexpr const char* kReceiving = ".receiving.dcm";

// fsync of a file or folder: a rename is durable once the folder holding the
// new name is flushed (rename(2), fsync(2)).
bool flush(const fs::path& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return false;
    const bool flushed = ::fsync(fd) == 0;
    return ::close(fd) == 0 && flushed;
}

Result<void> renameDurably(const fs::path& from, const fs::path& to) {
    std::error_code ec;
    fs::rename(from, to, ec);
    if (ec) return Error{format("Cannot rename '{}' to '{}': {}.", from.string(), to.string(), ec.message())};
    if (!flush(to.parent_path()) || !flush(from.parent_path()))
        return Error{format("Cannot flush '{}' to disk after renaming it.", to.string())};
    return success();
}

// The spool's lock, held while it lives: flock(2) on a descriptor of its
// own, so that it excludes other processes and other threads alike.
class SpoolLock {
public:
    explicit SpoolLock(const fs::path& root) : fd_(::open((root / kLock).c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0600)) {
        if (fd_ >= 0)
            while (::flock(fd_, LOCK_EX) != 0 && errno == EINTR) {}
    }
    ~SpoolLock() {
        if (fd_ >= 0) ::close(fd_);
    }
    SpoolLock(const SpoolLock&) = delete;
    SpoolLock& operator=(const SpoolLock&) = delete;

private:
    int fd_;
};

std::vector<fs::path> subfolders(const fs::path& dir) {
    std::vector<fs::path> found;
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
        if (it->is_directory(ec)) found.push_back(it->path());
    std::sort(found.begin(), found.end());
    return found;
}

// The number in an association's folder name ("a0000000000000042"), 0 for other names.
std::uint64_t associationNumber(const fs::path& dir) {
    const std::string name = dir.filename().string();
    if (name.size() != 17 || name[0] != 'a') return 0;
    std::uint64_t number = 0;
    for (const char c : name.substr(1)) {
        if (c < '0' || c > '9') return 0;
        number = number * 10 + static_cast<std::uint64_t>(c - '0');
    }
    return number;
}

std::uint64_t bytesUnder(const fs::path& dir) {
    std::uint64_t total = 0;
    std::error_code ec;
    for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
        if (it->is_regular_file(ec)) total += it->file_size(ec);
    return total;
}

}  // namespace

Result<Spool> Spool::open(const fs::path& root, std::vector<std::string>& events) {
    std::error_code ec;
    for (const char* part : {kIncoming, kReleased, kSeries, kImporting, kFailed}) {
        fs::create_directories(root / part, ec);
        if (ec) return Error{format("Cannot create the spool folder '{}': {}.", (root / part).string(), ec.message())};
    }
    fs::permissions(root, fs::perms::owner_all, ec);
    if (ec) return Error{format("Cannot make the spool '{}' private (0700): {}.", root.string(), ec.message())};
    Spool spool(root);
    // Numbers continue after the highest in the spool, so that a series'
    // deliveries keep sorting in the order they arrived.
    std::vector<fs::path> named = subfolders(root / kIncoming);
    const auto committed = subfolders(root / kReleased);
    named.insert(named.end(), committed.begin(), committed.end());
    for (const char* part : {kSeries, kImporting})
        for (const fs::path& series : subfolders(root / part)) {
            const auto deliveries = subfolders(series);
            named.insert(named.end(), deliveries.begin(), deliveries.end());
        }
    for (const fs::path& dir : named)
        spool.nextAssociation_ = std::max(spool.nextAssociation_, associationNumber(dir) + 1);
    // An association still incoming was cut off by a kill: it was never
    // released, so none of it may become a case.
    for (const fs::path& cut : subfolders(root / kIncoming)) {
        const std::uint64_t bytes = bytesUnder(cut);
        fs::remove_all(cut, ec);
        events.push_back(format("Discarded association {} ({} bytes), cut off before it was released.",
                                cut.filename().string(), bytes));
    }
    // A released association whose filing a kill interrupted is complete.
    for (const fs::path& released : subfolders(root / kReleased)) {
        auto filed = spool.fileReleased(released.filename().string());
        events.push_back(
            filed ? format("Filed association {}, released before the restart.", released.filename().string())
                  : filed.error().message);
    }
    // A series whose import a kill interrupted was not imported: it waits again.
    for (const fs::path& importing : subfolders(root / kImporting)) {
        auto put = spool.putBack(importing);
        events.push_back(put ? format("Series {} was being imported before the restart; it waits again.",
                                      importing.filename().string())
                             : put.error().message);
    }
    for (const SpooledSeries& waiting : spool.waitingSeries())
        events.push_back(format("Series {} is waiting in the spool to be imported.", waiting.key));
    return spool;
}

std::string Spool::newAssociationId() {
    char id[24];
    std::snprintf(id, sizeof id, "a%016llu", static_cast<unsigned long long>(nextAssociation_++));
    return id;
}

fs::path Spool::incomingDir(const std::string& association) const { return root_ / kIncoming / association; }

fs::path Spool::receivingPath(const std::string& association) const {
    std::error_code ec;
    fs::create_directories(incomingDir(association), ec);
    return incomingDir(association) / kReceiving;
}

Result<fs::path> Spool::fileObject(const std::string& association, const std::string& seriesKey,
                                   const std::string& objectKey) {
    const fs::path received = receivingPath(association);
    const fs::path dir = incomingDir(association) / seriesKey;
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) return Error{format("Cannot create '{}': {}.", dir.string(), ec.message())};
    if (!flush(received)) return Error{format("Cannot flush '{}' to disk.", received.string())};
    // The folder is flushed once, when the association is released (release).
    const fs::path target = dir / (objectKey + ".dcm");
    fs::rename(received, target, ec);
    if (ec) return Error{format("Cannot rename '{}' to '{}': {}.", received.string(), target.string(), ec.message())};
    return target;
}

void Spool::discardSeries(const std::string& association, const std::string& seriesKey) {
    std::error_code ec;
    fs::remove_all(incomingDir(association) / seriesKey, ec);
    fs::remove_all(root_ / kSeries / seriesKey, ec);
}

void Spool::discardAssociation(const std::string& association) {
    std::error_code ec;
    fs::remove_all(incomingDir(association), ec);
}

Result<std::vector<std::string>> Spool::release(const std::string& association) {
    std::error_code ec;
    fs::remove(receivingPath(association), ec);
    // The folders of the series must be on disk before the commit.
    for (const fs::path& series : subfolders(incomingDir(association)))
        if (!flush(series)) return Error{format("Cannot flush '{}' to disk.", series.string())};
    VOLFOCUS_TRY(renameDurably(incomingDir(association), root_ / kReleased / association));
    return fileReleased(association);
}

std::string Spool::recoverAssociation(const std::string& association) {
    std::error_code ec;
    const std::uint64_t bytes = bytesUnder(incomingDir(association));
    const bool incoming = fs::exists(incomingDir(association), ec);
    fs::remove_all(incomingDir(association), ec);
    if (fs::exists(root_ / kReleased / association, ec)) {
        auto filed = fileReleased(association);
        return filed ? format("Filed association {}, released before its process ended.", association)
                     : filed.error().message;
    }
    return incoming ? format("Discarded association {} ({} bytes), cut off before it was released.", association, bytes)
                    : std::string();
}

Result<void> Spool::putBack(const fs::path& importing) {
    const fs::path waiting = root_ / kSeries / importing.filename();
    std::error_code ec;
    fs::create_directories(waiting, ec);
    if (ec) return Error{format("Cannot create '{}': {}.", waiting.string(), ec.message())};
    for (const fs::path& delivery : subfolders(importing))
        VOLFOCUS_TRY(renameDurably(delivery, waiting / delivery.filename()));
    fs::remove_all(importing, ec);
    if (ec) return Error{format("Cannot remove '{}': {}.", importing.string(), ec.message())};
    return success();
}

Result<std::vector<std::string>> Spool::fileReleased(const std::string& association) {
    const fs::path released = root_ / kReleased / association;
    const SpoolLock lock(root_);
    std::error_code ec;
    std::vector<std::string> filed;
    for (const fs::path& series : subfolders(released)) {
        const fs::path waiting = root_ / kSeries / series.filename();
        fs::create_directories(waiting, ec);
        if (ec) return Error{format("Cannot create '{}': {}.", waiting.string(), ec.message())};
        VOLFOCUS_TRY(renameDurably(series, waiting / association));
        filed.push_back(series.filename().string());
    }
    fs::remove_all(released, ec);
    if (ec) return Error{format("Cannot remove '{}': {}.", released.string(), ec.message())};
    return filed;
}

std::uint64_t Spool::spooledBytes(const std::string& seriesKey) const {
    return bytesUnder(root_ / kSeries / seriesKey);
}

std::vector<SpooledSeries> Spool::waitingSeries() const {
    std::vector<SpooledSeries> waiting;
    for (const fs::path& dir : subfolders(root_ / kSeries)) waiting.push_back({dir.filename().string(), dir});
    return waiting;
}

std::string Spool::latestDelivery(const SpooledSeries& series) const {
    const auto deliveries = subfolders(series.dir);
    return deliveries.empty() ? std::string() : deliveries.back().filename().string();
}

Result<SpooledSeries> Spool::takeForImport(const SpooledSeries& series) {
    const fs::path importing = root_ / kImporting / series.key;
    const SpoolLock lock(root_);
    std::error_code ec;
    // Left by an import whose process ended: its deliveries join this one.
    if (fs::exists(importing, ec)) VOLFOCUS_TRY(putBack(importing));
    VOLFOCUS_TRY(renameDurably(series.dir, importing));
    return SpooledSeries{series.key, importing};
}

void Spool::keepLatestDeliveries(const SpooledSeries& series) const {
    // Deliveries are sorted by association id, which sorts by time: the
    // latest copy of each object is the last seen.
    std::map<std::string, fs::path> latest;
    std::error_code ec;
    for (const fs::path& delivery : subfolders(series.dir)) {
        for (fs::directory_iterator it(delivery, ec), end; !ec && it != end; it.increment(ec)) {
            const std::string name = it->path().filename().string();
            auto [slot, fresh] = latest.try_emplace(name, it->path());
            if (!fresh) {
                fs::remove(slot->second, ec);
                slot->second = it->path();
            }
        }
    }
}

void Spool::removeSeries(const std::string& seriesKey) {
    std::error_code ec;
    fs::remove_all(root_ / kSeries / seriesKey, ec);
}

void Spool::removeSeries(const SpooledSeries& series) {
    std::error_code ec;
    fs::remove_all(series.dir, ec);
}

Result<fs::path> Spool::moveToFailed(const SpooledSeries& series, const std::string& reason) {
    // SERIES-1, SERIES-2 ...: a series sent again and failing again keeps both.
    fs::path failed;
    std::error_code ec;
    for (int n = 1; failed.empty() || fs::exists(failed, ec); ++n)
        failed = root_ / kFailed / format("{}-{}", series.key, n);
    VOLFOCUS_TRY(renameDurably(series.dir, failed));
    VOLFOCUS_TRY(writeFileAtomically(failed / "reason.txt", reason + "\n"));
    return failed;
}

}  // namespace volfocus::inbox
