#pragma once
// Debian's Orthanc as the PACS of the e2e tests (the inbox's and the
// outbox's): a temporary configuration on 127.0.0.1, its REST API driven
// with curl, its process started and stopped by the test.

#include "core/Format.h"
#include "support/ChildProcess.h"

#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

namespace volfocus::testing {

inline const char* const kOrthanc = "/usr/sbin/Orthanc";

// A port free on 127.0.0.1 now, for a server that cannot be told to pick
// one itself; a clash shows as the server not answering.
inline int freePort() {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in where{};
    where.sin_family = AF_INET;
    where.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t length = sizeof where;
    int port = 0;
    if (::bind(fd, reinterpret_cast<sockaddr*>(&where), sizeof where) == 0 &&
        ::getsockname(fd, reinterpret_cast<sockaddr*>(&where), &length) == 0)
        port = ntohs(where.sin_port);
    ::close(fd);
    return port;
}

struct OrthancSetup {
    std::filesystem::path storage;
    int httpPort = 0;
    // Its DICOM server's port, 0 for none (it only sends).
    int dicomPort = 0;
    // "DicomModalities" entries, as Orthanc's JSON: "name" : [ "AET", "host", port ].
    std::string modalities;
};

// Orthanc 1.10 has no HTTP bind address: with RemoteAccessAllowed false it
// answers 127.0.0.1 only; its DICOM server takes any calling AE title.
inline std::string orthancConfig(const OrthancSetup& s) {
    return format(R"({
  "Name" : "VolFocusTestPacs",
  "StorageDirectory" : "{}",
  "IndexDirectory" : "{}",
  "HttpServerEnabled" : true,
  "HttpPort" : {},
  "RemoteAccessAllowed" : false,
  "AuthenticationEnabled" : false,
  "DicomServerEnabled" : {},
  "DicomAet" : "ORTHANC",
  "DicomPort" : {},
  "DicomCheckCalledAet" : true,
  "DicomModalities" : { {} },
  "DicomScuTimeout" : 60,
  "Plugins" : [ ]
}
)",
                  s.storage.string(), s.storage.string(), s.httpPort, s.dicomPort != 0 ? "true" : "false",
                  s.dicomPort != 0 ? s.dicomPort : 4242, s.modalities);
}

// Orthanc with `setup` (its storage created), its log in `dir`/orthanc.log;
// waitUntilUp() polls its REST API.
class Orthanc {
public:
    Orthanc(const std::filesystem::path& dir, OrthancSetup setup)
        : rest_(format("http://127.0.0.1:{}", setup.httpPort)), dir_(dir) {
        std::filesystem::create_directories(setup.storage);
        std::ofstream(dir / "orthanc.json") << orthancConfig(setup);
        process_.emplace(kOrthanc, std::vector<std::string>{(dir / "orthanc.json").string()}, dir / "orthanc.log");
    }
    bool waitUntilUp() {
        return eventually([&] { return runTool("curl -s -f " + rest_ + "/system", dir_ / "system.log") == 0; });
    }
    // GET `path` of the REST API: its body, empty when it fails.
    std::string get(const std::string& path) const { return runCommand("curl -s -f " + rest_ + path).output; }
    const std::string& rest() const { return rest_; }
    std::string log() const { return slurp(dir_ / "orthanc.log"); }
    int stop() { return process_->stop(SIGTERM); }

private:
    std::string rest_;
    std::filesystem::path dir_;
    std::optional<ChildProcess> process_;
};

}  // namespace volfocus::testing
