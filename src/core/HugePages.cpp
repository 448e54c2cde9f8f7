#include "core/HugePages.h"

#include <cstdint>
#include <sys/mman.h>

namespace volfocus {

void adviseHugePages(void* data, std::size_t bytes) {
    constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;
    const auto start = reinterpret_cast<std::uintptr_t>(data);
    const std::uintptr_t first = (start + kHugePage - 1) & ~(kHugePage - 1);
    const std::uintptr_t end = (start + bytes) & ~(kHugePage - 1);
    if (end <= first) return;
#ifdef MADV_HUGEPAGE
    // Advice only: a kernel without transparent huge pages refuses it
    // (EINVAL), and the buffer works as before.
    (void)::madvise(reinterpret_cast<void*>(first), end - first, MADV_HUGEPAGE);
#endif
}

}  // namespace volfocus
