#include "kiosk/CaseLibraryWatcher.h"

#include "core/Format.h"
#include "io/CaseFile.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>

#include <sys/inotify.h>
#include <sys/stat.h>
#include <unistd.h>

namespace volfocus::kiosk {

namespace fs = std::filesystem;

namespace {
// A case folder renamed in or out (writeCase's rename, a replaced case's
// old folder moved aside), made or removed; and the library folder itself
// going away, which ends the watch (IN_IGNORED follows).
constexpr std::uint32_t kCaseEvents = IN_MOVED_TO | IN_MOVED_FROM | IN_CREATE | IN_DELETE;
constexpr std::uint32_t kLibraryGone = IN_DELETE_SELF | IN_MOVE_SELF | IN_IGNORED | IN_UNMOUNT;

std::string stamp(const fs::path& p) {
    struct stat st {};
    if (::stat(p.c_str(), &st) != 0) return "-";
    return volfocus::format("{}:{}.{}:{}", st.st_ino, st.st_mtim.tv_sec, st.st_mtim.tv_nsec, st.st_size);
}
std::string notWatched(const fs::path& library, int error) {
    return volfocus::format("The case library {} cannot be watched ({}); it is looked at every {} s instead.",
                            library.string(), std::strerror(error), CaseLibraryWatcher::kRescanUs / 1'000'000);
}
}  // namespace

std::string libraryFingerprint(const fs::path& library) {
    std::error_code ec;
    std::string out;
    for (fs::directory_iterator it(library, ec), end; !ec && it != end; it.increment(ec)) {
        const fs::path& dir = it->path();
        const std::string name = dir.filename().string();
        if (name.empty() || name[0] == '.') continue;  // a case being written (io/CaseLibrary.h)
        out += volfocus::format("{} {} {} {} {}\n", name, stamp(dir), stamp(dir / io::kCaseJsonName),
                                stamp(dir / io::kVolumeRawName), stamp(dir / io::kThumbnailName));
    }
    return out;
}

CaseLibraryWatcher::CaseLibraryWatcher(fs::path library, std::int64_t nowUs)
    : library_(std::move(library)), inotify_(inotify_init1(IN_NONBLOCK | IN_CLOEXEC)), lastLookUs_(nowUs) {
    if (inotify_ < 0) problem_ = notWatched(library_, errno);
    addWatch();
    fingerprint_ = libraryFingerprint(library_);
}

CaseLibraryWatcher::~CaseLibraryWatcher() {
    if (inotify_ >= 0) ::close(inotify_);  // drops the watch with it
}

void CaseLibraryWatcher::addWatch() {
    if (inotify_ < 0 || watch_ >= 0) return;
    // IN_ONLYDIR: a library path that is a file is not watched.
    watch_ = inotify_add_watch(inotify_, library_.c_str(), kCaseEvents | IN_DELETE_SELF | IN_MOVE_SELF | IN_ONLYDIR);
    const int error = errno;
    problem_.clear();
    if (watch_ < 0 && error != ENOENT) problem_ = notWatched(library_, error);
}

bool CaseLibraryWatcher::drainEvents() {
    if (inotify_ < 0) return false;
    bool changed = false;
    // Aligned for the kernel's struct inotify_event records (inotify(7)).
    alignas(inotify_event) std::array<char, 4096> buffer{};
    for (;;) {
        const ssize_t n = ::read(inotify_, buffer.data(), buffer.size());
        if (n <= 0) break;  // EAGAIN: nothing more queued
        for (ssize_t at = 0; at + static_cast<ssize_t>(sizeof(inotify_event)) <= n;) {
            inotify_event event{};
            std::copy_n(buffer.data() + at, sizeof event, reinterpret_cast<char*>(&event));  // inotify(7)'s layout
            at += static_cast<ssize_t>(sizeof event + event.len);
            if (event.mask & IN_Q_OVERFLOW) changed = true;  // events were lost: list it anyway
            if (event.wd != watch_) continue;
            if (event.mask & kCaseEvents) changed = true;
            if (event.mask & kLibraryGone) {
                changed = true;
                if (!(event.mask & IN_IGNORED)) inotify_rm_watch(inotify_, watch_);
                watch_ = -1;  // watched again when a library is back there
            }
        }
    }
    return changed;
}

bool CaseLibraryWatcher::poll(std::int64_t nowUs) {
    if (drainEvents()) lastEventUs_ = nowUs;
    const bool quiet = lastEventUs_ && nowUs - *lastEventUs_ >= kQuietUs;
    const bool lookDue = nowUs - lastLookUs_ >= kRescanUs;
    if (!quiet && !lookDue) return false;
    if (lookDue) addWatch();  // the library may have appeared (or come back)
    if (quiet) lastEventUs_.reset();
    lastLookUs_ = nowUs;
    // Only a change listCases would see: a hidden folder being filled is none.
    std::string now = libraryFingerprint(library_);
    if (now == fingerprint_) return false;
    fingerprint_ = std::move(now);
    return true;
}

}  // namespace volfocus::kiosk
