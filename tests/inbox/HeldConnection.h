#pragma once
// A TCP connection to the inbox on 127.0.0.1 from a chosen source address
// (any 127.x.y.z is this machine), held open by a test that plays a sender
// which connects and then says nothing, or only part of a PDU.

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <string>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

namespace volfocus::testing {

// A TCP connection to the inbox from `source`, held open until it goes.
class HeldConnection {
public:
    HeldConnection(const std::string& source, int port) : fd_(::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0)) {
        sockaddr_in from{};
        from.sin_family = AF_INET;
        ::inet_pton(AF_INET, source.c_str(), &from.sin_addr);
        sockaddr_in to{};
        to.sin_family = AF_INET;
        to.sin_port = htons(static_cast<std::uint16_t>(port));
        ::inet_pton(AF_INET, "127.0.0.1", &to.sin_addr);
        connected_ = fd_ >= 0 && ::bind(fd_, reinterpret_cast<sockaddr*>(&from), sizeof from) == 0 &&
                     ::connect(fd_, reinterpret_cast<sockaddr*>(&to), sizeof to) == 0;
    }
    ~HeldConnection() {
        if (fd_ >= 0) ::close(fd_);
    }
    HeldConnection(const HeldConnection&) = delete;
    HeldConnection& operator=(const HeldConnection&) = delete;

    bool connected() const { return connected_; }
    bool send(const std::string& bytes) {
        return ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(bytes.size());
    }
    // Whether the inbox closes it within `timeout` (what it sends first,
    // such as an A-ABORT, is read and dropped); 0 looks once, now.
    bool closedByInbox(std::chrono::milliseconds timeout) {
        const auto end = std::chrono::steady_clock::now() + timeout;
        for (;;) {
            const auto left =
                std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
            pollfd ready{fd_, POLLIN, 0};
            if (::poll(&ready, 1, static_cast<int>(std::max<long long>(left.count(), 0))) > 0) {
                char buffer[4096];
                if (::recv(fd_, buffer, sizeof buffer, 0) <= 0) return true;
            } else if (left.count() <= 0) {
                return false;
            }
        }
    }

private:
    int fd_;
    bool connected_ = false;
};

}  // namespace volfocus::testing
