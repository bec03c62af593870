cmake_minimum_required(VERSION 3.22)
project(ptisim VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the renderer and SLAM are useless slow.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PTISIM_WERROR "Treat compiler warnings as errors" OFF)
option(PTISIM_SANITIZE "Build with sanitizers: ON = AddressSanitizer + UBSan, thread = ThreadSanitizer" OFF)
option(PTISIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PTISIM_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
# libFuzzer targets of every parser (tests/fuzz, run by tools/fuzz): the
# libraries holding parsers get coverage instrumentation
# (-fsanitize=fuzzer-no-link), the targets libFuzzer's main. Clang only; with
# the ASan + UBSan build, whose runtime also gives the unit tests linking
# those libraries the coverage hooks.
option(PTISIM_FUZZ "Build the libFuzzer targets of tests/fuzz (clang, with PTISIM_SANITIZE=ON)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Unity builds by default: the heavy headers (Eigen, OpenCV, Ceres, PCL) are
# parsed and their templates instantiated once per batch of files instead of
# per file. -DCMAKE_UNITY_BUILD=OFF builds file by file.
if(NOT DEFINED CMAKE_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
endif()
# Never tune for the build machine's CPU: Debian's PCL is built for generic x86-64 and Eigen's
# alignment must match it. The baseline is x86-64-v2 instead (SSE4.2 and POPCNT, on every x86-64
# CPU since 2009): without AVX, Eigen keeps its 16-byte alignment, and without FMA every result
# is the same bit for bit (the default run's outputs are identical); the whole default run took
# 117.7 s of CPU against 122.0 s for generic x86-64. -DPTISIM_CPU_BASELINE= builds for the
# compiler's default.
set(PTISIM_CPU_BASELINE "x86-64-v2" CACHE STRING "-march for x86-64 builds (empty: none)")
if(PTISIM_CPU_BASELINE AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  add_compile_options(-march=${PTISIM_CPU_BASELINE})
endif()

if(PTISIM_FUZZ)
  string(TOLOWER "${PTISIM_SANITIZE}" ptisim_sanitize)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PTISIM_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  if(NOT PTISIM_SANITIZE OR ptisim_sanitize STREQUAL "thread")
    message(FATAL_ERROR "PTISIM_FUZZ needs PTISIM_SANITIZE=ON (AddressSanitizer + UBSan)")
  endif()
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/tools/cmake)
include(PtisimHelpers)
include(PtisimDependencies)

if(PTISIM_BUILD_TESTS)
  enable_testing()
endif()

add_subdirectory(slam)
add_subdirectory(sim)
add_subdirectory(tools)
if(PTISIM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
