#include "inbox/InboxServer.h"

#include "core/Format.h"
#include "inbox/InboxLog.h"
#include "inbox/SeriesImport.h"
#include "inbox/Spool.h"
#include "inbox/StorageProvider.h"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <map>
#include <vector>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

namespace volfocus::inbox {

namespace fs = std::filesystem;

namespace {

// The listening socket, closed with its owner.
class ListeningSocket {
public:
    explicit ListeningSocket(int fd) : fd_(fd) {}
    ~ListeningSocket() {
        if (fd_ >= 0) ::close(fd_);
    }
    ListeningSocket(const ListeningSocket&) = delete;
    ListeningSocket& operator=(const ListeningSocket&) = delete;
    int fd() const { return fd_; }

private:
    int fd_;
};

Result<std::unique_ptr<ListeningSocket>> listenOn(const std::string& address, int port) {
    sockaddr_in where{};
    where.sin_family = AF_INET;
    where.sin_port = htons(static_cast<std::uint16_t>(port));
    if (::inet_pton(AF_INET, address.c_str(), &where.sin_addr) != 1)
        return Error{format("--bind takes an IPv4 address such as 0.0.0.0 or 127.0.0.1, not \"{}\".", address)};
    auto socket = std::make_unique<ListeningSocket>(::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0));
    if (socket->fd() < 0) return Error{format("Cannot create a TCP socket: {}.", std::strerror(errno))};
    const int reuse = 1;
    ::setsockopt(socket->fd(), SOL_SOCKET, SO_REUSEADDR, &reuse, sizeof reuse);
    if (::bind(socket->fd(), reinterpret_cast<const sockaddr*>(&where), sizeof where) != 0 ||
        ::listen(socket->fd(), 16) != 0)
        return Error{format("Cannot listen on {}:{}: {}.", address, port, std::strerror(errno))};
    return socket;
}

int boundPort(int fd) {
    sockaddr_in bound{};
    socklen_t length = sizeof bound;
    if (::getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &length) != 0) return -1;
    return ntohs(bound.sin_port);
}

std::string peerOf(const sockaddr_in& peer) {
    char text[INET_ADDRSTRLEN] = "?";
    ::inet_ntop(AF_INET, &peer.sin_addr, text, sizeof text);
    return format("{}:{}", text, ntohs(peer.sin_port));
}

}  // namespace

struct InboxServer::State {
    InboxConfig config;
    std::unique_ptr<ListeningSocket> socket;
    std::unique_ptr<Spool> spool;
    // When each waiting series last had a delivery, on the monotonic clock:
    // setting the wall clock never rushes or stalls an import. After a
    // restart the series waiting in the spool settle anew.
    std::map<std::string, std::chrono::steady_clock::time_point> lastDelivery;
};

InboxServer::InboxServer(std::unique_ptr<State> state) : state_(std::move(state)) {}
InboxServer::~InboxServer() = default;

Result<std::unique_ptr<InboxServer>> InboxServer::open(const InboxConfig& config) {
    auto state = std::make_unique<State>();
    state->config = config;
    std::error_code ec;
    if (!fs::is_directory(config.cases, ec))
        return Error{format("The case library '{}' is not a folder.", config.cases.string())};
    std::vector<std::string> events;
    VOLFOCUS_TRY(auto spool, Spool::open(config.spool, events));
    state->spool = std::make_unique<Spool>(std::move(spool));
    for (const std::string& event : events) logEvent(event);
    for (const SpooledSeries& waiting : state->spool->waitingSeries())
        state->lastDelivery[waiting.key] = std::chrono::steady_clock::now();
    VOLFOCUS_TRY(auto socket, listenOn(config.bindAddress, config.port));
    state->socket = std::move(socket);
    return std::unique_ptr<InboxServer>(new InboxServer(std::move(state)));
}

int InboxServer::port() const { return boundPort(state_->socket->fd()); }

Result<void> InboxServer::run(const std::atomic<bool>& stop) {
    const InboxConfig& c = state_->config;
    StorageProvider provider(c, *state_->spool, stop);
    std::string callers;
    for (const std::string& caller : c.allowedCallers) callers += (callers.empty() ? "" : ", ") + caller;
    logEvent(format("Listening on {}:{} as AE \"{}\" for {}; cases go to '{}', the spool is '{}'.", c.bindAddress,
                    port(), c.aeTitle, callers, c.cases.string(), c.spool.string()));
    while (!stop.load()) {
        pollfd ready{state_->socket->fd(), POLLIN, 0};
        const int polled = ::poll(&ready, 1, 1000);
        if (polled < 0 && errno != EINTR)
            return Error{format("Waiting for a connection failed: {}.", std::strerror(errno))};
        if (polled > 0 && !stop.load()) {
            sockaddr_in peer{};
            socklen_t length = sizeof peer;
            const int connection =
                ::accept4(state_->socket->fd(), reinterpret_cast<sockaddr*>(&peer), &length, SOCK_CLOEXEC);
            if (connection >= 0) {
                for (const std::string& series : provider.serve(connection, peerOf(peer)))
                    state_->lastDelivery[series] = std::chrono::steady_clock::now();
            }
        }
        if (!stop.load()) importSettledSeries();
    }
    logEvent("Stopped.");
    return success();
}

void InboxServer::importSettledSeries() {
    Spool& spool = *state_->spool;
    const auto settle = std::chrono::seconds(state_->config.settleSeconds);
    const auto now = std::chrono::steady_clock::now();
    for (const SpooledSeries& series : spool.waitingSeries()) {
        // A series the map does not know yet starts settling now.
        const auto [last, fresh] = state_->lastDelivery.try_emplace(series.key, now);
        if (fresh || now - last->second < settle) continue;
        state_->lastDelivery.erase(last);
        spool.keepLatestDeliveries(series);
        const SeriesImportOutcome outcome = importSpooledSeries(series, state_->config.cases);
        // The spool is tidied before the line is logged: what the log says is done.
        switch (outcome.kind) {
        case SeriesImportOutcome::Kind::written:
            spool.removeSeries(series.key);
            logEvent(format("Series {}: wrote case {} ({} slices).", series.key, outcome.caseId, outcome.slices));
            break;
        case SeriesImportOutcome::Kind::alreadyInLibrary:
            spool.removeSeries(series.key);
            logEvent(format("Series {}: already in the library as case {} (same volume checksum); not written again.",
                            series.key, outcome.caseId));
            break;
        case SeriesImportOutcome::Kind::failed: {
            auto failed = spool.moveToFailed(series, outcome.message);
            // Never retried every second: kept aside, or removed if it cannot be.
            if (!failed) spool.removeSeries(series.key);
            logEvent(format("Series {}: import failed, nothing written to the library: {} {}", series.key,
                            outcome.message,
                            failed ? format("(kept in '{}')", failed->string())
                                   : format("(removed, as it cannot be moved aside: {})", failed.error().message)));
            break;
        }
        }
    }
}

}  // namespace volfocus::inbox
