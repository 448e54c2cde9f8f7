#pragma once
// volfocus-inbox at work: listens on --bind:--port and serves each
// association in a process of its own (StorageProvider.h), several side by
// side, each filing into its own spool folder (Spool.h). Every series that
// has had no delivery for --settle seconds is imported (SeriesImport.h) in
// a process of its own too, one at a time, from the spool's importing/
// folder, so that a delivery of the same series arriving meanwhile waits
// for the next import instead of racing this one. A series whose import
// fails is moved to the spool's failed/ folder with its reason; nothing of
// it reaches the library.
//
// The limits (InboxConfig.h): at most --max-associations at once, and
// --max-per-address from one IPv4 address; a connection beyond either is
// closed at once and logged with its address, never queued, so that
// connections that never speak cannot keep the theatre's case out. A
// connection that sends no A-ASSOCIATE-RQ within --request-timeout, and an
// association that stops within a message for --dimse-timeout, end.
//
// Why processes rather than threads: DCMTK's network layer hands an
// accepted socket to DcmSCP through a process-wide global
// (dcmExternalSocketHandle), and whatever goes wrong inside DCMTK (an
// exception, an abort, a bad pointer) then ends only its own association's
// process. The listening process runs no DCMTK code at all; when a child
// ends any other way than by finishing, the listener discards what the
// child left in the spool (Spool::recoverAssociation) and logs why. Only a
// signal ends the listener.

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
    // Until `stop` is set (SIGTERM): the associations in progress are told
    // to stop (SIGTERM), cut at their next command and so discarded.
    Result<void> run(const std::atomic<bool>& stop);

private:
    struct State;
    explicit InboxServer(std::unique_ptr<State> state);
    void acceptConnections();
    void startAssociation(int connection, const std::string& address, const std::string& peer);
    void reapChildren();
    void startSettledImport();
    void stopChildren();

    std::unique_ptr<State> state_;
};

}  // namespace volfocus::inbox
