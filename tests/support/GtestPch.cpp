// The translation unit that compiles GoogleTest's precompiled header for
// every test suite (tests/CMakeLists.txt, REUSE_FROM).
