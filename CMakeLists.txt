cmake_minimum_required(VERSION 3.20)
project(mogra VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MOGRA_WERROR "Treat warnings as errors (CI sets this)" OFF)
option(MOGRA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MOGRA_BUILD_TESTS "Build the test suite" ON)
option(MOGRA_BUILD_BENCH "Build the benchmarks" ON)
option(MOGRA_FUZZ "Build the libFuzzer targets (clang; everything with ASan + UBSan)" OFF)
option(MOGRA_PYTHON "Build the Python module (python/, needs pybind11-dev)" ON)

# The libraries are linked into the `mogra` executable and into the Python module (a shared
# object), so they are compiled position-independent. -fno-semantic-interposition keeps GCC
# inlining and devirtualising across the library's own functions as it does without -fPIC.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# One place for the project's warning and sanitizer flags; every module target links it.
add_library(mogra_options INTERFACE)
target_compile_options(mogra_options INTERFACE -Wall -Wextra -Wshadow -Wnon-virtual-dtor -Wpedantic)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(mogra_options INTERFACE -fno-semantic-interposition)
endif()
if(MOGRA_WERROR)
  target_compile_options(mogra_options INTERFACE -Werror)
endif()
# GCC 12 reports -Wrestrict falsely inside std::string's operator+ at -O2 (GCC bug 105651,
# fixed in GCC 13); with -Werror it would fail any "literal" + std::string expression.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(mogra_options INTERFACE -Wno-restrict)
endif()
# GCC 12 under -fsanitize=address,undefined at -O2 reports -Wmaybe-uninitialized falsely inside
# libstdc++'s std::regex/std::function (the annotator's API and load tests, through cpp-httplib);
# only the sanitizer build sees it, and with -Werror it fails those tests' compile.
if(MOGRA_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(mogra_options INTERFACE -Wno-maybe-uninitialized)
endif()
if(MOGRA_SANITIZE)
  target_compile_options(mogra_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                 -fno-sanitize-recover=undefined)
  target_link_options(mogra_options INTERFACE -fsanitize=address,undefined)
endif()
if(MOGRA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MOGRA_FUZZ needs clang (libFuzzer): configure with CXX=clang++ CC=clang")
  endif()
  # Coverage instrumentation for libFuzzer in every library; the fuzz executables link the
  # fuzzer itself (fuzz/CMakeLists.txt).
  target_compile_options(mogra_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                                                 -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(mogra_options INTERFACE -fsanitize=address,undefined)
endif()
target_include_directories(mogra_options INTERFACE ${PROJECT_SOURCE_DIR})

find_package(Threads REQUIRED)
find_package(glm REQUIRED)
find_package(OpenEXR 3 REQUIRED)
find_package(TinyGLTF REQUIRED)
# FBX import (importers/fbx_import.cpp): Debian's libassimp-dev.
find_package(assimp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(OpenSSL REQUIRED)
# libdeflate compresses the take files' ZIP chunks (db/take_exr_encode.cpp); it ships no CMake
# config, only a pkg-config file.
find_package(PkgConfig REQUIRED)
pkg_check_modules(Deflate REQUIRED IMPORTED_TARGET libdeflate)

add_subdirectory(core)
add_subdirectory(body)
add_subdirectory(importers)
add_subdirectory(db)
add_subdirectory(annotate)
add_subdirectory(annotate/server)
add_subdirectory(grammars)
add_subdirectory(synth)
add_subdirectory(board)
add_subdirectory(cli)
add_subdirectory(fuzz)
if(MOGRA_PYTHON AND NOT MOGRA_FUZZ AND NOT MOGRA_SANITIZE)
  add_subdirectory(python)
endif()

if(MOGRA_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(MOGRA_BUILD_BENCH)
  add_subdirectory(bench)
endif()
