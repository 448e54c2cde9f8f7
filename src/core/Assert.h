#pragma once
// Contract violations: a caller broke a promise the code relies on (an
// index outside the volume, a window of no width). That is a programmer's
// error, not a user's, so it is no Result value: VOLFOCUS_ASSERT prints the
// function, the condition and why it must hold to stderr and aborts.
// Errors a user can cause (files, input, devices) stay values.
//
// On in debug builds (no NDEBUG) and where VOLFOCUS_ASSERTS is defined (the
// sanitizer and fuzz builds, CMakeLists.txt); off in release, where the
// condition is not evaluated.

#include <cstdio>
#include <cstdlib>

namespace volfocus::detail {

[[noreturn]] inline void contractViolated(const char* function, const char* condition, const char* message,
                                          const char* file, int line) {
    std::fprintf(stderr, "%s: contract violated: %s (%s), at %s:%d\n", function, message, condition, file, line);
    std::fflush(stderr);
    std::abort();
}

}  // namespace volfocus::detail

#if !defined(NDEBUG) || defined(VOLFOCUS_ASSERTS)
#define VOLFOCUS_ASSERT(condition, message)                                                                            \
    ((condition) ? static_cast<void>(0)                                                                                \
                 : ::volfocus::detail::contractViolated(__func__, #condition, message, __FILE__, __LINE__))
#else
// Not evaluated, but still compiled, so that it cannot rot.
#define VOLFOCUS_ASSERT(condition, message) static_cast<void>(sizeof((condition) ? 1 : 0))
#endif
