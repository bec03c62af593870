# Project helpers: every module's CMakeLists.txt is one call to these.

# LLVM's lld when the toolchain takes it (tools/setup installs it): linking
# ptisim took 0.8 s against 7 s with GNU ld (measured here), and the build
# links about ninety programs. -DPTISIM_LLD=OFF keeps the default linker.
option(PTISIM_LLD "Link with lld when available" ON)
if(PTISIM_LLD)
  include(CheckLinkerFlag)
  check_linker_flag(CXX "-fuse-ld=lld" PTISIM_HAVE_LLD)
  if(PTISIM_HAVE_LLD)
    add_link_options(-fuse-ld=lld)
  endif()
endif()

set(PTISIM_WARNINGS -Wall -Wextra -Wpedantic -Wno-unused-parameter)

function(ptisim_apply_flags target)
  target_compile_options(${target} PRIVATE ${PTISIM_WARNINGS})
  if(PTISIM_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  # PTISIM_SANITIZE: ON = AddressSanitizer + UBSan; "thread" = ThreadSanitizer
  # (cannot be combined with ASan), with line tables (-g1) so that race
  # reports name file:line.
  string(TOLOWER "${PTISIM_SANITIZE}" sanitize)
  if(sanitize STREQUAL "thread")
    target_compile_options(${target} PRIVATE -fsanitize=thread -fno-omit-frame-pointer -g1)
    target_link_options(${target} PRIVATE -fsanitize=thread)
  elseif(PTISIM_SANITIZE)
    # UBSan without its null, alignment and vptr checks: those instrument
    # every member access and nearly double the compile time (measured: 95 s
    # against 54 s for slam/geometry); ASan reports a null dereference anyway.
    set(ubsan -fsanitize=undefined -fno-sanitize=null,alignment,vptr)
    target_compile_options(${target} PRIVATE -fsanitize=address ${ubsan} -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address ${ubsan})
  endif()
endfunction()

# ptisim_add_library(NAME SRCS a.cc b.cc PUBLIC_LINK x y PRIVATE_LINK z)
# Defines library target NAME (e.g. slam_core) with includes rooted at the repo.
function(ptisim_add_library name)
  cmake_parse_arguments(ARG "" "" "SRCS;PUBLIC_LINK;PRIVATE_LINK" ${ARGN})
  add_library(${name} STATIC ${ARG_SRCS})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_LINK} PRIVATE ${ARG_PRIVATE_LINK})
  ptisim_apply_flags(${name})
endfunction()

# ptisim_add_executable(NAME SRCS ... LINK ...)
function(ptisim_add_executable name)
  cmake_parse_arguments(ARG "" "" "SRCS;LINK" ${ARGN})
  add_executable(${name} ${ARG_SRCS})
  target_link_libraries(${name} PRIVATE ${ARG_LINK})
  ptisim_apply_flags(${name})
endfunction()

# ptisim_add_test(NAME SRCS a_test.cc LINK libs... [LABELS l])
# One ctest name per test file, run from the repository root so tests can
# read scenes/ and assets/.
#
# Under ASan + UBSan the "heavy" tests (whole rendered flights through SLAM)
# are not built: tools/test runs them in the Release pass only.
function(ptisim_add_test name)
  cmake_parse_arguments(ARG "" "" "SRCS;LINK;LABELS" ${ARGN})
  string(TOLOWER "${PTISIM_SANITIZE}" sanitize)
  if("heavy" IN_LIST ARG_LABELS AND PTISIM_SANITIZE AND NOT sanitize STREQUAL "thread")
    return()
  endif()
  add_executable(${name} ${ARG_SRCS})
  target_link_libraries(${name} PRIVATE ${ARG_LINK} GTest::gtest GTest::gtest_main)
  ptisim_apply_flags(${name})
  # One precompiled header (GoogleTest, Eigen, OpenCV core) for every test.
  if(TARGET ptisim_test_pch)
    target_precompile_headers(${name} REUSE_FROM ptisim_test_pch)
  endif()
  add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  if(ARG_LABELS)
    set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}")
  endif()
endfunction()

# ptisim_add_test_pch(): the precompiled header the tests share; call once
# before the first ptisim_add_test.
function(ptisim_add_test_pch)
  add_library(ptisim_test_pch OBJECT ${PROJECT_SOURCE_DIR}/tests/testing/test_pch.cc)
  target_link_libraries(ptisim_test_pch PRIVATE GTest::gtest Eigen3::Eigen ptisim::opencv)
  ptisim_apply_flags(ptisim_test_pch)
  target_precompile_headers(ptisim_test_pch PRIVATE <gtest/gtest.h> <Eigen/Core>
                            <Eigen/Geometry> <opencv2/core.hpp>)
endfunction()

# ptisim_add_benchmark(NAME SRCS ... LINK ...)
function(ptisim_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SRCS;LINK" ${ARGN})
  if(NOT PTISIM_BUILD_BENCHMARKS)
    return()
  endif()
  add_executable(${name} ${ARG_SRCS})
  target_link_libraries(${name} PRIVATE ${ARG_LINK} benchmark::benchmark)
  ptisim_apply_flags(${name})
endfunction()

# ptisim_add_fuzz_target(NAME SRCS a_fuzz.cc LINK libs...)
# A libFuzzer program (PTISIM_FUZZ only): SRCS define
# ptisim::fuzz::FuzzOneInput; tests/fuzz/fuzz_entry.cc is libFuzzer's entry
# point around it. Run through tools/fuzz, not ctest. The libraries that
# hold parsers get coverage instrumentation in tests/fuzz/CMakeLists.txt.
function(ptisim_add_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "SRCS;LINK" ${ARGN})
  add_executable(${name} ${ARG_SRCS} ${PROJECT_SOURCE_DIR}/tests/fuzz/fuzz_entry.cc)
  target_link_libraries(${name} PRIVATE ${ARG_LINK} ptisim_fuzz_util)
  ptisim_apply_flags(${name})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer-no-link)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()
