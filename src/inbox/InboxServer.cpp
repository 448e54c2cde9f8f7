#include "inbox/InboxServer.h"

#include "core/Format.h"
#include "inbox/InboxLog.h"
#include "inbox/SeriesImport.h"
#include "inbox/Spool.h"
#include "inbox/StorageProvider.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <exception>
#include <functional>
#include <map>
#include <new>
#include <thread>
#include <vector>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

namespace volfocus::inbox {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

// What a child process exits with when its work threw (sysexits.h EX_SOFTWARE).
constexpr int kChildFailed = 70;
// What an association's process exits with when no whole A-ASSOCIATE-RQ
// came within --request-timeout (sysexits.h EX_TEMPFAIL).
constexpr int kRequestTimedOut = 75;
// How long a stopping inbox waits for its children before it kills them;
// systemd's TimeoutStopSec (10 s) leaves room for it.
constexpr auto kStopGrace = std::chrono::seconds(5);
// Connections waiting to be accepted: a flood is accepted and closed as
// fast as it comes, and a theatre's senders never find the queue full.
constexpr int kBacklog = 128;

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
    // Non-blocking: the loop accepts every connection waiting, then goes on.
    auto socket = std::make_unique<ListeningSocket>(::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0));
    if (socket->fd() < 0) return Error{format("Cannot create a TCP socket: {}.", std::strerror(errno))};
    const int reuse = 1;
    ::setsockopt(socket->fd(), SOL_SOCKET, SO_REUSEADDR, &reuse, sizeof reuse);
    if (::bind(socket->fd(), reinterpret_cast<const sockaddr*>(&where), sizeof where) != 0 ||
        ::listen(socket->fd(), kBacklog) != 0)
        return Error{format("Cannot listen on {}:{}: {}.", address, port, std::strerror(errno))};
    return socket;
}

int boundPort(int fd) {
    sockaddr_in bound{};
    socklen_t length = sizeof bound;
    if (::getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &length) != 0) return -1;
    return ntohs(bound.sin_port);
}

std::string addressOf(const sockaddr_in& peer) {
    char text[INET_ADDRSTRLEN] = "?";
    ::inet_ntop(AF_INET, &peer.sin_addr, text, sizeof text);
    return text;
}

// How a child process ended, as the end of a sentence.
std::string howItEnded(int status) {
    if (WIFSIGNALED(status))
        return format("was ended by signal {} ({})", WTERMSIG(status), ::strsignal(WTERMSIG(status)));
    return format("exited with code {}", WEXITSTATUS(status));
}

bool endedWell(int status) { return WIFEXITED(status) && WEXITSTATUS(status) == 0; }

// Runs `work` in a child process, which ends with it: its exit code is
// `work`'s, or kChildFailed when it threw. The child dies with the
// listener (PR_SET_PDEATHSIG), so that a killed inbox leaves no
// association behind that could still write to the spool. The child's
// exit is _exit: what the listener's objects hold (the listening socket,
// the spool) belongs to the listener, and its destructors are not the
// child's to run. -1 when no process could be made.
pid_t runInChild(const std::function<int()>& work, const std::function<void(const std::string&)>& failed) {
    const pid_t listener = ::getpid();
    const pid_t pid = ::fork();
    if (pid != 0) return pid;
    if (::prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || ::getppid() != listener) ::_exit(kChildFailed);
    int code = kChildFailed;
    try {
        code = work();
    } catch (const std::bad_alloc&) {
        failed("out of memory");
    } catch (const std::exception& e) {
        failed(format("internal error: {}", e.what()));
    } catch (...) {
        failed("an exception of unknown type");
    }
    ::_exit(code);
}

// DCMTK bounds the wait for an association request's first byte by the
// ACSE timeout, but then reads the rest of the PDU without one: a sender
// that stops in the middle of its A-ASSOCIATE-RQ would hold its process
// for ever. The alarm bounds the whole request; StorageProvider clears it
// once the request has arrived (notifyAssociationRequest).
extern "C" void requestTimedOut(int) { ::_exit(kRequestTimedOut); }

}  // namespace

struct InboxServer::State {
    InboxConfig config;
    std::unique_ptr<ListeningSocket> socket;
    std::unique_ptr<Spool> spool;
    const std::atomic<bool>* stop = nullptr;

    struct Child {
        enum class Kind { association, import } kind = Kind::association;
        std::string address;   // association: the peer's IPv4 address, for --max-per-address
        std::string peer;      // association: address:port
        std::string id;        // association: its id in the spool
        SpooledSeries series;  // import: the series, in importing/
    };
    std::map<pid_t, Child> children;
    bool importing = false;

    // Each waiting series' latest delivery and when it was first seen, on
    // the monotonic clock: setting the wall clock never rushes or stalls an
    // import. After a restart the series waiting in the spool settle anew.
    struct Delivery {
        std::string latest;
        Clock::time_point seen;
    };
    std::map<std::string, Delivery> deliveries;
    Clock::time_point lastImportCheck;

    int associationsFrom(const std::string& address) const {
        int n = 0;
        for (const auto& entry : children)
            if (entry.second.kind == Child::Kind::association && entry.second.address == address) ++n;
        return n;
    }
    int associations() const {
        int n = 0;
        for (const auto& entry : children)
            if (entry.second.kind == Child::Kind::association) ++n;
        return n;
    }
    // Whether an association still in progress has brought objects of the
    // series: its import waits for that association's end.
    bool beingDelivered(const std::string& seriesKey) const {
        std::error_code ec;
        for (const auto& entry : children)
            if (entry.second.kind == Child::Kind::association &&
                fs::exists(spool->incomingDir(entry.second.id) / seriesKey, ec))
                return true;
        return false;
    }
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
    VOLFOCUS_TRY(auto socket, listenOn(config.bindAddress, config.port));
    state->socket = std::move(socket);
    return std::unique_ptr<InboxServer>(new InboxServer(std::move(state)));
}

int InboxServer::port() const { return boundPort(state_->socket->fd()); }

Result<void> InboxServer::run(const std::atomic<bool>& stop) {
    const InboxConfig& c = state_->config;
    state_->stop = &stop;
    std::string callers;
    for (const std::string& caller : c.allowedCallers) callers += (callers.empty() ? "" : ", ") + caller;
    logEvent(format("Listening on {}:{} as AE \"{}\" for {}; cases go to '{}', the spool is '{}'; at most {} "
                    "associations at once, {} from one address.",
                    c.bindAddress, port(), c.aeTitle, callers, c.cases.string(), c.spool.string(), c.maxAssociations,
                    c.maxAssociationsPerAddress));
    while (!stop.load()) {
        pollfd ready{state_->socket->fd(), POLLIN, 0};
        // A tenth of a second: how late an ended child is noticed at most.
        const int polled = ::poll(&ready, 1, 100);
        if (polled < 0 && errno != EINTR) {
            stopChildren();
            return Error{format("Waiting for a connection failed: {}.", std::strerror(errno))};
        }
        reapChildren();
        if (stop.load()) break;
        if (polled > 0) acceptConnections();
        startSettledImport();
    }
    stopChildren();
    logEvent("Stopped.");
    return success();
}

void InboxServer::acceptConnections() {
    const InboxConfig& c = state_->config;
    for (;;) {
        sockaddr_in peer{};
        socklen_t length = sizeof peer;
        const int connection =
            ::accept4(state_->socket->fd(), reinterpret_cast<sockaddr*>(&peer), &length, SOCK_CLOEXEC);
        if (connection < 0) {
            // EAGAIN: none left. EMFILE and the like pass; the connection
            // waits in the backlog for the next round.
            if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR && errno != ECONNABORTED)
                logEvent(format("Accepting a connection failed: {}.", std::strerror(errno)));
            if (errno == EINTR || errno == ECONNABORTED) continue;
            return;
        }
        const std::string address = addressOf(peer);
        const std::string from = format("{}:{}", address, ntohs(peer.sin_port));
        std::string refusal;
        if (state_->associations() >= c.maxAssociations)
            refusal =
                format("{} associations are in progress, as many as --max-associations allows", state_->associations());
        else if (state_->associationsFrom(address) >= c.maxAssociationsPerAddress)
            refusal = format("{} associations from {} are in progress, as many as --max-per-address allows",
                             state_->associationsFrom(address), address);
        if (!refusal.empty()) {
            ::close(connection);
            logEvent(format("Refused the connection from {} at once: {}.", from, refusal));
            continue;
        }
        startAssociation(connection, address, from);
    }
}

void InboxServer::startAssociation(int connection, const std::string& address, const std::string& peer) {
    State& s = *state_;
    const std::string id = s.spool->newAssociationId();
    const InboxConfig& config = s.config;
    Spool& spool = *s.spool;
    const std::atomic<bool>& stop = *s.stop;
    const int listening = s.socket->fd();
    const pid_t pid = runInChild(
        [&] {
            ::close(listening);
            std::signal(SIGALRM, requestTimedOut);
            ::alarm(static_cast<unsigned>(config.requestSeconds));
            // No single read of the association waits longer than
            // --dimse-timeout, whatever part of a PDU it is in.
            const timeval patience{config.dimseSeconds, 0};
            ::setsockopt(connection, SOL_SOCKET, SO_RCVTIMEO, &patience, sizeof patience);
            StorageProvider provider(config, spool, stop);
            provider.serve(connection, peer, id);
            return 0;
        },
        [&](const std::string& why) { logEvent(format("Association {} from {} ended on {}.", id, peer, why)); });
    ::close(connection);
    if (pid < 0) {
        logEvent(format("Refused the connection from {}: no process can be started for it ({}).", peer,
                        std::strerror(errno)));
        return;
    }
    State::Child child;
    child.kind = State::Child::Kind::association;
    child.address = address;
    child.peer = peer;
    child.id = id;
    s.children[pid] = child;
}

void InboxServer::reapChildren() {
    State& s = *state_;
    for (;;) {
        int status = 0;
        const pid_t pid = ::waitpid(-1, &status, WNOHANG);
        if (pid <= 0) return;
        const auto found = s.children.find(pid);
        if (found == s.children.end()) continue;
        const State::Child child = found->second;
        s.children.erase(found);
        if (child.kind == State::Child::Kind::association) {
            if (WIFEXITED(status) && WEXITSTATUS(status) == kRequestTimedOut)
                logEvent(format("The connection from {} sent no whole association request within --request-timeout "
                                "{} s; closed.",
                                child.peer, s.config.requestSeconds));
            else if (!endedWell(status))
                logEvent(format("The process of association {} from {} {}; the other associations go on.", child.id,
                                child.peer, howItEnded(status)));
            // Whatever it left unfinished: discarded, or filed if it had released.
            const std::string recovered = s.spool->recoverAssociation(child.id);
            if (!recovered.empty()) logEvent(recovered);
            continue;
        }
        s.importing = false;
        if (endedWell(status) || s.stop->load()) continue;  // when stopping, the next start puts it back
        const std::string reason = format("The import's process {}.", howItEnded(status));
        auto failed = s.spool->moveToFailed(child.series, reason);
        if (!failed) s.spool->removeSeries(child.series);
        logEvent(format("Series {}: import failed, nothing written to the library: {} {}", child.series.key, reason,
                        failed ? format("(kept in '{}')", failed->string())
                               : format("(removed, as it cannot be moved aside: {})", failed.error().message)));
    }
}

void InboxServer::startSettledImport() {
    State& s = *state_;
    const auto now = Clock::now();
    // Four looks a second at the spool's series/ folder are enough.
    if (now - s.lastImportCheck < std::chrono::milliseconds(250)) return;
    s.lastImportCheck = now;
    const auto settle = std::chrono::seconds(s.config.settleSeconds);
    std::vector<std::string> present;
    for (const SpooledSeries& series : s.spool->waitingSeries()) {
        present.push_back(series.key);
        const std::string latest = s.spool->latestDelivery(series);
        auto [delivery, fresh] = s.deliveries.try_emplace(series.key, State::Delivery{latest, now});
        if (fresh) continue;
        if (delivery->second.latest != latest) {
            delivery->second = State::Delivery{latest, now};
            continue;
        }
        if (s.importing || now - delivery->second.seen < settle || s.beingDelivered(series.key)) continue;
        s.deliveries.erase(delivery);
        auto taken = s.spool->takeForImport(series);
        if (!taken) {
            logEvent(format("Series {}: cannot be taken for import: {}", series.key, taken.error().message));
            continue;
        }
        const SpooledSeries importing = *taken;
        Spool& spool = *s.spool;
        const fs::path& cases = s.config.cases;
        const int listening = s.socket->fd();
        const pid_t pid = runInChild(
            [&] {
                ::close(listening);
                // A stopping inbox ends its import at once; the next start
                // puts the series back to wait (Spool::open).
                std::signal(SIGTERM, SIG_DFL);
                spool.keepLatestDeliveries(importing);
                const SeriesImportOutcome outcome = importSpooledSeries(importing, cases);
                // The spool is tidied before the line is logged: what the log says is done.
                switch (outcome.kind) {
                case SeriesImportOutcome::Kind::written:
                    spool.removeSeries(importing);
                    logEvent(
                        format("Series {}: wrote case {} ({} slices).", importing.key, outcome.caseId, outcome.slices));
                    break;
                case SeriesImportOutcome::Kind::alreadyInLibrary:
                    spool.removeSeries(importing);
                    logEvent(format("Series {}: already in the library as case {} (same volume checksum); not "
                                    "written again.",
                                    importing.key, outcome.caseId));
                    break;
                case SeriesImportOutcome::Kind::failed: {
                    auto failed = spool.moveToFailed(importing, outcome.message);
                    // Never retried every second: kept aside, or removed if it cannot be.
                    if (!failed) spool.removeSeries(importing);
                    logEvent(
                        format("Series {}: import failed, nothing written to the library: {} {}", importing.key,
                               outcome.message,
                               failed ? format("(kept in '{}')", failed->string())
                                      : format("(removed, as it cannot be moved aside: {})", failed.error().message)));
                    break;
                }
                }
                return 0;
            },
            [&](const std::string& why) {
                logEvent(format("Series {}: the import ended on {}.", importing.key, why));
            });
        if (pid < 0) {
            logEvent(format("Series {}: no process can be started for its import ({}); it waits.", importing.key,
                            std::strerror(errno)));
            auto back = spool.putBack(importing.dir);
            if (!back) logEvent(back.error().message);
            continue;
        }
        State::Child child;
        child.kind = State::Child::Kind::import;
        child.series = importing;
        s.children[pid] = child;
        s.importing = true;
    }
    // Forget the series that have gone (imported, or discarded by a limit).
    for (auto it = s.deliveries.begin(); it != s.deliveries.end();)
        it = std::find(present.begin(), present.end(), it->first) == present.end() ? s.deliveries.erase(it)
                                                                                   : std::next(it);
}

void InboxServer::stopChildren() {
    State& s = *state_;
    for (const auto& entry : s.children) ::kill(entry.first, SIGTERM);
    const auto end = Clock::now() + kStopGrace;
    while (!s.children.empty() && Clock::now() < end) {
        reapChildren();
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    for (const auto& entry : s.children) ::kill(entry.first, SIGKILL);
    while (!s.children.empty()) {
        const std::size_t before = s.children.size();
        reapChildren();
        if (s.children.size() == before) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
}

}  // namespace volfocus::inbox
