#include "io/Outbox.h"

#include "core/AtomicFile.h"
#include "core/Format.h"
#include "io/OutboxWrite.h"

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcfilefo.h>
#include <dcmtk/dcmdata/dcuid.h>

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace volfocus::io {
namespace {

std::string reason() { return std::strerror(errno); }

Result<void> syncPath(const fs::path& path, int flags) {
    const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
    if (fd < 0) return Error{format("Cannot open '{}' to flush it to disk: {}.", path.string(), reason())};
    const bool synced = ::fsync(fd) == 0;
    const std::string why = synced ? std::string() : reason();
    ::close(fd);
    if (!synced) return Error{format("Cannot flush '{}' to disk: {}.", path.string(), why)};
    return success();
}

}  // namespace

Result<void> checkResultsStudy(const CaseInfo& info) {
    if (info.sourceKind != "dicom" || info.studyUid.empty()) {
        const std::string what = info.sourceKind.empty() ? std::string("an unknown source") : "a " + info.sourceKind;
        return Error{format("The case comes from {} ('{}'), not from a DICOM study: there is no study in the PACS "
                            "to put its pictures and measurements in, so nothing is written.",
                            what, info.source)};
    }
    return success();
}

Result<void> putSourceStudy(DcmItem& item, const CaseInfo& s) {
    const std::pair<DcmTagKey, const std::string*> values[] = {
        {DCM_PatientName, &s.patientName},
        {DCM_PatientID, &s.patientId},
        {DCM_PatientBirthDate, &s.patientBirthDate},
        {DCM_PatientSex, &s.patientSex},
        {DCM_StudyInstanceUID, &s.studyUid},
        {DCM_StudyDate, &s.studyDate},
        {DCM_StudyTime, &s.studyTime},
        {DCM_StudyID, &s.studyId},
        {DCM_AccessionNumber, &s.accessionNumber},
        {DCM_ReferringPhysicianName, &s.referringPhysician},
        {DCM_StudyDescription, &s.studyDescription},
    };
    // The names are the source's bytes, in its character set.
    OFCondition c =
        s.characterSet.empty() ? EC_Normal : item.putAndInsertString(DCM_SpecificCharacterSet, s.characterSet.c_str());
    for (const auto& [tag, value] : values) {
        if (c.good()) c = item.putAndInsertString(tag, value->c_str());
    }
    if (c.bad()) return Error{format("Cannot set the study's attributes: {}.", c.text())};
    return success();
}

Result<void> prepareOutbox(const fs::path& dir) {
    for (const fs::path& p : {dir, dir / kOutboxSent, dir / kOutboxFailed}) {
        std::error_code ec;
        const bool created = fs::create_directories(p, ec);
        if (ec) return Error{format("Cannot create the outbox folder '{}': {}.", p.string(), ec.message())};
        if (!created || p == dir) continue;
        // The writer (the kiosk, UMask=0077) and the sender are two users in
        // the outbox's group: sent/ and failed/, made by either, give the
        // group what the outbox itself gives it, so the sender can move into
        // them (systemd/volfocus.sysusers.conf).
        const fs::perms group = fs::status(dir, ec).permissions() & fs::perms::group_all;
        if (!ec) fs::permissions(p, group, fs::perm_options::add, ec);
        if (ec) return Error{format("Cannot open the outbox folder '{}' to its group: {}.", p.string(), ec.message())};
    }
    return success();
}

bool isOutboxTemporary(std::string_view fileName) {
    return fileName.starts_with('.') || fileName.find(".tmp-") != std::string_view::npos;
}

Result<fs::path> moveInOutbox(const fs::path& file, std::string_view subfolder, std::string_view why) {
    const fs::path dir = file.parent_path() / subfolder;
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) return Error{format("Cannot create '{}': {}.", dir.string(), ec.message())};
    const fs::path target = dir / file.filename();
    if (!why.empty()) {
        VOLFOCUS_TRY(writeFileAtomically(fs::path(target.string() + kOutboxReasonSuffix), std::string(why) + "\n"));
    }
    if (::rename(file.c_str(), target.c_str()) != 0) {
        return Error{format("Cannot move '{}' to '{}': {}.", file.string(), target.string(), reason())};
    }
    VOLFOCUS_TRY(syncPath(dir, O_RDONLY | O_DIRECTORY));
    VOLFOCUS_TRY(syncPath(file.parent_path(), O_RDONLY | O_DIRECTORY));
    return target;
}

Result<fs::path> writeToOutbox(const fs::path& dir, DcmFileFormat& file, const std::string& name) {
    VOLFOCUS_TRY(prepareOutbox(dir));
    const fs::path target = dir / name;
    std::string temporary = target.string() + ".tmp-XXXXXX";
    const int fd = ::mkstemp(temporary.data());
    if (fd < 0) return Error{format("Cannot create a temporary file beside '{}': {}.", target.string(), reason())};
    auto discard = [&] { ::unlink(temporary.c_str()); };
    // mkstemp's 0600, whatever the umask: the sender is another user, in
    // the outbox's group (systemd/volfocus.sysusers.conf), and reads it.
    const bool shared = ::fchmod(fd, 0640) == 0;
    const std::string chmodWhy = shared ? std::string() : reason();
    ::close(fd);
    if (!shared) {
        discard();
        return Error{format("Cannot make '{}' readable to the sender's group: {}.", temporary, chmodWhy)};
    }
    // DCMTK's condition says only that the stream ended ("I/O suspension or
    // premature end of stream"); the system's reason (a full disk) is errno.
    errno = 0;
    const OFCondition saved = file.saveFile(temporary.c_str(), EXS_LittleEndianExplicit);
    if (saved.bad()) {
        const std::string why = errno != 0 ? format("{} ({})", reason(), saved.text()) : std::string(saved.text());
        discard();
        return Error{format("Cannot write '{}': {}.", target.string(), why)};
    }
    if (auto synced = syncPath(temporary, O_RDONLY); !synced) {
        discard();
        return synced.error();
    }
    if (::rename(temporary.c_str(), target.c_str()) != 0) {
        const std::string why = reason();
        discard();
        return Error{format("Cannot move the new '{}' into place: {}.", target.string(), why)};
    }
    VOLFOCUS_TRY(syncPath(dir, O_RDONLY | O_DIRECTORY));
    return target;
}

std::string newDicomUid() {
    char uid[100];
    dcmGenerateUniqueIdentifier(uid, SITE_INSTANCE_UID_ROOT);
    return uid;
}

}  // namespace volfocus::io
