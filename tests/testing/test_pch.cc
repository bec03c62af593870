// The translation unit that builds the tests' shared precompiled header
// (ptisim_add_test_pch in tools/cmake/PtisimHelpers.cmake); it has no code.
