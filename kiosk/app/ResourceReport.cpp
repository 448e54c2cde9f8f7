#include "kiosk/app/ResourceReport.h"

#include "core/Format.h"
#include "core/ParseNumber.h"
#include "core/TextWords.h"
#include "render/GlObjects.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <malloc.h>

namespace volfocus::kiosk {

namespace {
// Open descriptors and resident memory of this process, from /proc/self.
long openDescriptors() {
    std::error_code ec;
    long n = 0;
    for (std::filesystem::directory_iterator it("/proc/self/fd", ec), end; !ec && it != end; it.increment(ec)) ++n;
    return ec ? -1 : n - 1;  // less the one the listing itself holds open
}

long residentKb() {
    std::ifstream in("/proc/self/status");
    for (std::string line; std::getline(in, line);)
        if (line.rfind("VmRSS:", 0) == 0) {
            const auto words = splitWords(std::string_view(line).substr(6));  // "12345 kB"
            const Result<long> kb = parseWholeNumber<long>(words.empty() ? std::string_view() : words[0]);
            return kb ? *kb : -1;
        }
    return -1;
}
}  // namespace

std::string resourceReport(long frame, std::size_t cachedTexts) {
    const render::GlObjectCounts gl = render::liveGlObjects();
    std::string objects;
    for (int k = 0; k < render::kGlKindCount; ++k)
        objects += volfocus::format("{}{} {}", k == 0 ? "" : ", ", gl.live[k],
                                    render::toString(static_cast<render::GlKind>(k)));
    // glibc's view of the heap: bytes in use against bytes held (sbrk
    // arenas and mmapped blocks); held growing while in use does not is
    // fragmentation, not a leak.
    const struct mallinfo2 heap = mallinfo2();
    return volfocus::format("Frame {}: live GL objects {} ({} cached text textures); {} open file descriptors; {} kB "
                            "resident; malloc {} kB in use of {} kB held.",
                            frame, objects, cachedTexts, openDescriptors(), residentKb(),
                            (heap.uordblks + heap.hblkhd) / 1024, (heap.arena + heap.hblkhd) / 1024);
}

}  // namespace volfocus::kiosk
