#pragma once
// Whether this test binary is built with AddressSanitizer (the sanitizer
// tree, build-asan/), for the few tests that do less there: what they prove
// about memory is proven by less work, and the normal suite does it all.

// GCC says __SANITIZE_ADDRESS__, clang 14 only __has_feature.
#if defined(__SANITIZE_ADDRESS__)
#define VOLFOCUS_ADDRESS_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define VOLFOCUS_ADDRESS_SANITIZER 1
#endif
#endif
#ifndef VOLFOCUS_ADDRESS_SANITIZER
#define VOLFOCUS_ADDRESS_SANITIZER 0
#endif

namespace volfocus::test {
inline constexpr bool kUnderAddressSanitizer = VOLFOCUS_ADDRESS_SANITIZER;
}  // namespace volfocus::test
