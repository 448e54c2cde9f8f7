#pragma once
// The inbox's spool, the only place where objects wait before they become a
// case. A kill at any moment never lets half a series into the library,
// because an object only moves on by renames that are each complete or not
// done at all:
//
//   incoming/ASSOC/SERIES/OBJECT.dcm  an association in progress: each object
//                                     received under a temporary name, fsynced
//                                     and renamed (receivingPath, fileObject)
//   released/ASSOC/                   an association released normally: one
//                                     rename of its incoming folder commits it
//   series/SERIES/ASSOC/OBJECT.dcm    its series, one folder per delivery, each
//                                     renamed in whole out of released/
//   importing/SERIES/ASSOC/...        a settled series taken out of series/ by
//                                     one rename while it is imported, so that
//                                     a delivery arriving meanwhile starts a
//                                     new series/SERIES/ and is never removed
//                                     with the imported one
//   failed/SERIES-N/                  a series whose import failed; reason.txt
//                                     says why, an administrator clears it
//
// ASSOC is the association's number (16 digits, one more than any in the
// spool, so that names sort in the order of arrival and no clock is read),
// SERIES and OBJECT the
// keys of the Series and SOP Instance UIDs (InboxLog.h). On open, incoming/
// (associations cut off by a kill) is discarded, released/ is filed into
// series/ and importing/ put back there; series/ is kept and imported once
// it has settled.
//
// Several associations use one spool at once, each in its own process
// (InboxServer.h): each only writes under its own incoming/ASSOC/, and the
// two moves that touch series/ from different processes (filing a released
// delivery, taking a series for import) hold the spool's lock (flock(2) on
// .lock), so that a delivery is filed either before a series is taken (and
// imported with it) or after (and waits in a new series/SERIES/).

#include "core/Result.h"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace volfocus::inbox {

struct SpooledSeries {
    std::string key;
    std::filesystem::path dir;
};

class Spool {
public:
    // Creates the layout under `root` (mode 0700: it holds patient data) and
    // recovers from a kill; `events` gets a sentence per thing done.
    static Result<Spool> open(const std::filesystem::path& root, std::vector<std::string>& events);

    const std::filesystem::path& root() const { return root_; }

    // A new association's id, unique and later than every earlier one;
    // given out by the process that owns the spool, before the association
    // starts in its own process.
    std::string newAssociationId();
    std::filesystem::path incomingDir(const std::string& association) const;
    // Where an object is received before it is checked and filed.
    std::filesystem::path receivingPath(const std::string& association) const;
    // Moves a received, checked object to its name in the association's
    // folder, flushed to disk first; replaces a re-sent object.
    Result<std::filesystem::path> fileObject(const std::string& association, const std::string& seriesKey,
                                             const std::string& objectKey);
    // Drops what an association brought of one series, or all of it.
    void discardSeries(const std::string& association, const std::string& seriesKey);
    void discardAssociation(const std::string& association);
    // After an association's process ended without finishing it (a crash, a
    // kill): what it left in incoming/ is discarded, and a release it had
    // committed (released/) is filed, as on open. A sentence when anything
    // was done, else empty.
    std::string recoverAssociation(const std::string& association);

    // Commits a normally released association and files it into series/;
    // the keys of the series it delivered.
    Result<std::vector<std::string>> release(const std::string& association);

    // Bytes already waiting in series/ for a series.
    std::uint64_t spooledBytes(const std::string& seriesKey) const;
    std::vector<SpooledSeries> waitingSeries() const;
    // The name of a waiting series' latest delivery (association ids sort by
    // arrival), empty if it has none: a new name means a new delivery.
    std::string latestDelivery(const SpooledSeries& series) const;
    // Moves a settled series from series/ to importing/ (one rename, under
    // the spool's lock); the series as it now lies there.
    Result<SpooledSeries> takeForImport(const SpooledSeries& series);
    // Puts a series in importing/ (left by a kill, or not imported after
    // all) back into series/, beside any delivery that came meanwhile.
    Result<void> putBack(const std::filesystem::path& importing);
    // Every object of a series once: a re-sent object is kept from its
    // latest delivery and the older copies removed.
    void keepLatestDeliveries(const SpooledSeries& series) const;
    void removeSeries(const std::string& seriesKey);
    // Removes a series' folder wherever it lies (series/ or importing/).
    void removeSeries(const SpooledSeries& series);
    // Moves the series to failed/ with `reason` beside it; the folder.
    Result<std::filesystem::path> moveToFailed(const SpooledSeries& series, const std::string& reason);

private:
    explicit Spool(std::filesystem::path root) : root_(std::move(root)) {}
    Result<std::vector<std::string>> fileReleased(const std::string& association);

    std::filesystem::path root_;
    std::uint64_t nextAssociation_ = 1;
};

}  // namespace volfocus::inbox
