#pragma once
// volfocus-inbox at work: listens on --bind:--port, serves one association
// at a time (StorageProvider.h; a PACS that opens a second one waits in the
// TCP backlog), and between associations imports every series that has had
// no delivery for --settle seconds (SeriesImport.h). A series whose import
// fails is moved to the spool's failed/ folder with its reason; nothing of
// it reaches the library.
//
// Imports run between associations on the same thread, so an import never
// races a delivery of the same series; an incoming association waits for
// the import in progress (seconds for a CTA), well within a PACS's
// association timeout.

#include "core/Result.h"
#include "inbox/InboxConfig.h"

#include <atomic>
#include <memory>

namespace volfocus::inbox {

class InboxServer {
public:
    // Binds the socket and opens the spool (discarding what a kill cut off).
    static Result<std::unique_ptr<InboxServer>> open(const InboxConfig& config);
    ~InboxServer();
    InboxServer(const InboxServer&) = delete;
    InboxServer& operator=(const InboxServer&) = delete;

    int port() const;
    // Until `stop` is set (SIGTERM); an association in progress is cut at
    // its next command, and so discarded.
    Result<void> run(const std::atomic<bool>& stop);

private:
    struct State;
    explicit InboxServer(std::unique_ptr<State> state);
    void importSettledSeries();

    std::unique_ptr<State> state_;
};

}  // namespace volfocus::inbox
