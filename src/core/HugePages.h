#pragma once
// Large zeroed buffers backed by 2 MB pages where the kernel allows it.
//
// Zeroing a fresh 96 MB voxel buffer (the full phantom's stack) faults in
// 24,000 pages of 4 KB; in a virtual machine each fault costs microseconds,
// about 0.2 s in all, a fifth of volfocus-import's processor time (issue 28).
// With transparent huge pages in "madvise" mode (Debian's default) the same
// buffer takes 48 faults once it is marked MADV_HUGEPAGE before its first
// touch. The contents are the same zeros either way; where the kernel has
// no huge pages the advice is ignored.

#include <cstddef>
#include <vector>

namespace volfocus {

// Buffers smaller than this keep the default (the advice is not worth a
// system call, and small ones come from malloc's heap, shared with others).
inline constexpr std::size_t kHugePageAdviceBytes = std::size_t{4} << 20;

// Asks for huge pages over the whole 2 MB pages inside [data, data + bytes).
void adviseHugePages(void* data, std::size_t bytes);

// `count` value-initialized (zero) elements; marked for huge pages before
// they are first written when the buffer is at least kHugePageAdviceBytes.
template <typename T>
std::vector<T> zeroedVector(std::size_t count) {
    std::vector<T> v;
    if (count * sizeof(T) >= kHugePageAdviceBytes) {
        v.reserve(count);
        adviseHugePages(v.data(), count * sizeof(T));
    }
    v.resize(count);
    return v;
}

// `count` copies of `value`, the same way.
template <typename T>
std::vector<T> filledVector(std::size_t count, const T& value) {
    std::vector<T> v;
    if (count * sizeof(T) >= kHugePageAdviceBytes) {
        v.reserve(count);
        adviseHugePages(v.data(), count * sizeof(T));
    }
    v.assign(count, value);
    return v;
}

}  // namespace volfocus
