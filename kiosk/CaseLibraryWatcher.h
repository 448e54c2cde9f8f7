#pragma once
// Notices the case library changing while the kiosk runs, so that OR staff
// never restart the kiosk to see a case: volfocus-inbox and volfocus-import
// write a case into a hidden folder and rename it into place (io/CaseFile.h
// writeCase), an administrator removes or replaces one.
//
// inotify(7) on the library folder itself sees a case folder renamed in or
// out, created or removed; it works on a read-only path (the kiosk's
// sandbox mounts the library read-only). A look at the library's
// fingerprint every kRescanUs catches what that watch cannot see: a library
// that did not exist at start and appears later, a case rewritten inside
// its folder, an overflowed event queue.
//
// Non-blocking and polled once a frame: poll() reads what the kernel has
// queued and says when the library should be listed again, once per
// change. A burst of events (the temporary folder made, filled, renamed) is
// listed once, after kQuietUs without events.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace volfocus::kiosk {

class CaseLibraryWatcher {
public:
    static constexpr std::int64_t kQuietUs = 300'000;
    static constexpr std::int64_t kRescanUs = 10'000'000;

    CaseLibraryWatcher(std::filesystem::path library, std::int64_t nowUs);
    ~CaseLibraryWatcher();
    CaseLibraryWatcher(const CaseLibraryWatcher&) = delete;
    CaseLibraryWatcher& operator=(const CaseLibraryWatcher&) = delete;

    // True when the library changed (its fingerprint, below) and has been
    // quiet since: list it now.
    bool poll(std::int64_t nowUs);
    // The kernel watches the library folder (false: only the periodic look).
    bool watching() const { return watch_ >= 0; }
    // Why it does not, a sentence naming the folder and the system's reason
    // (a library that does not exist yet is no problem: empty).
    const std::string& problem() const { return problem_; }

private:
    void addWatch();
    bool drainEvents();  // true when an event concerned the library

    std::filesystem::path library_;
    int inotify_ = -1;
    int watch_ = -1;
    std::string fingerprint_;
    std::string problem_;
    std::optional<std::int64_t> lastEventUs_;
    std::int64_t lastLookUs_ = 0;
};

// What poll() compares before it asks for a listing: every case folder's
// name, and the inode, modification time and size of the folder, its
// case.json, volume.raw and thumbnail (stat only, nothing read); empty when
// the library does not exist.
std::string libraryFingerprint(const std::filesystem::path& library);

}  // namespace volfocus::kiosk
