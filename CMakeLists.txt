cmake_minimum_required(VERSION 3.20)
project(gamma LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  # ccache caches objects built with a precompiled header only with this sloppiness.
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env
    CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime
    ${CCACHE_PROGRAM})
endif()
# ---- sanitizers and fuzzing (tests/fuzz/README.md) ---------------------------
# GAMMA_SANITIZE=address,undefined builds everything instrumented (GCC or clang);
# GAMMA_FUZZ=ON (clang only) builds the libFuzzer harness gamma_fuzz instead of the tests.
set(GAMMA_SANITIZE "" CACHE STRING "sanitizers to build with, e.g. address,undefined")
option(GAMMA_FUZZ "build the libFuzzer harnesses of tests/fuzz (clang)" OFF)
if(GAMMA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "GAMMA_FUZZ needs clang (cmake -DCMAKE_CXX_COMPILER=clang++ "
      "-DCMAKE_C_COMPILER=clang); this is ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
  if(NOT GAMMA_SANITIZE)
    set(GAMMA_SANITIZE address,undefined)
  endif()
endif()
if(GAMMA_SANITIZE)
  # UBSan reports abort (no recovery), so a finding fails the test or keeps the fuzz input.
  add_compile_options(-fsanitize=${GAMMA_SANITIZE} -fno-sanitize-recover=all
    -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${GAMMA_SANITIZE})
endif()

# gold links LibTorch binaries in a fraction of a second (see docs/toolchain notes).
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_LINK_OPTIONS "-fuse-ld=gold")
check_cxx_source_compiles("int main(){return 0;}" GAMMA_HAS_GOLD)
unset(CMAKE_REQUIRED_LINK_OPTIONS)
# (Not for sanitizer builds: gold cannot export the sanitizers' local symbols.)
if(GAMMA_HAS_GOLD AND NOT GAMMA_SANITIZE)
  add_link_options(-fuse-ld=gold)
endif()

find_package(Torch REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(yaml-cpp REQUIRED)
find_package(cxxopts REQUIRED)
find_package(ZLIB REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PNG REQUIRED)
find_library(MINIZIP_LIBRARY minizip REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(tinyobjloader REQUIRED)
find_library(RECAST_LIBRARY Recast REQUIRED)
find_library(DETOUR_LIBRARY Detour REQUIRED)
# Populations are led by a DetourCrowd crowd (src/scene/crowd.h), also in librecast-dev.
find_library(DETOUR_CROWD_LIBRARY DetourCrowd REQUIRED)
# Data-parallel training: c10d's ProcessGroupGloo ships in libtorch; its Gloo headers and
# library come with Debian's libgloo-dev (scripts/install-deps.sh).
find_library(GLOO_LIBRARY gloo REQUIRED)
find_path(GLOO_INCLUDE_DIR gloo/config.h REQUIRED)
find_path(RECAST_INCLUDE_DIR Recast.h PATH_SUFFIXES recastnavigation REQUIRED)
# `gamma view`: Debian's cpp-httplib is a compiled library (its header declares only).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

# ---- the library everything links ------------------------------------------
file(GLOB_RECURSE GAMMA_LIB_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/src/core/*.cpp
  ${CMAKE_SOURCE_DIR}/src/body/*.cpp
  ${CMAKE_SOURCE_DIR}/src/data/*.cpp
  ${CMAKE_SOURCE_DIR}/src/models/*.cpp
  ${CMAKE_SOURCE_DIR}/src/train/*.cpp
  ${CMAKE_SOURCE_DIR}/src/rl/*.cpp
  ${CMAKE_SOURCE_DIR}/src/infer/*.cpp
  ${CMAKE_SOURCE_DIR}/src/scene/*.cpp
  ${CMAKE_SOURCE_DIR}/src/view/*.cpp)
# The viewer page and its npm three.js are served from the source tree.
set_source_files_properties(${CMAKE_SOURCE_DIR}/src/view/viewer.cpp PROPERTIES
  COMPILE_DEFINITIONS GAMMA_VIEW_WEB_DIR="${CMAKE_SOURCE_DIR}/src/view/web")
# What the library's sources compile and link against.
add_library(gamma_deps INTERFACE)
target_include_directories(gamma_deps INTERFACE ${CMAKE_SOURCE_DIR}/src ${RECAST_INCLUDE_DIR})
target_link_libraries(gamma_deps INTERFACE torch Eigen3::Eigen yaml-cpp
  nlohmann_json::nlohmann_json HDF5::HDF5 PNG::PNG ${MINIZIP_LIBRARY} ZLIB::ZLIB
  TinyGLTF::TinyGLTF tinyobjloader::tinyobjloader ${RECAST_LIBRARY} ${DETOUR_CROWD_LIBRARY} ${DETOUR_LIBRARY}
  ${GLOO_LIBRARY} PkgConfig::HTTPLIB)
# Precompiled headers by weight of LibTorch include (cmake/GammaSources.cmake).
# GAMMA_NO_PCH=ON builds without them (to check that every source's includes are complete).
option(GAMMA_NO_PCH "build without precompiled headers" OFF)
set(GAMMA_UNITY 8 CACHE STRING "sources per unity-build batch (0: no unity build)")
include(cmake/GammaSources.cmake)
set(GAMMA_WARNINGS -Wall -Wextra -Wno-unused-parameter)
add_library(gamma_lib STATIC)
gamma_add_sources(gamma_lib SOURCES ${GAMMA_LIB_SOURCES} LIBS gamma_deps OPTIONS ${GAMMA_WARNINGS})
target_include_directories(gamma_lib PUBLIC ${CMAKE_SOURCE_DIR}/src)
# Headers its users need are public; the rest it links through gamma_deps.
target_link_libraries(gamma_lib PUBLIC torch Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json
  PRIVATE gamma_deps)

# ---- the application layer: commands over the domain folders -----------------
# src/cli: each command family's options, registration and run (cli/registry.h), and the
# config reference; a library so that the tests reach it. main.cpp is the executable.
file(GLOB GAMMA_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/cli/*.cpp)
list(REMOVE_ITEM GAMMA_CLI_SOURCES ${CMAKE_SOURCE_DIR}/src/cli/main.cpp)
add_library(gamma_cli STATIC)
gamma_add_sources(gamma_cli SOURCES ${GAMMA_CLI_SOURCES} LIBS gamma_deps cxxopts::cxxopts
  OPTIONS ${GAMMA_WARNINGS} PCH_FROM gamma_lib)
target_link_libraries(gamma_cli PUBLIC gamma_lib cxxopts::cxxopts PRIVATE gamma_deps)
add_executable(gamma)
gamma_add_sources(gamma SOURCES ${CMAKE_SOURCE_DIR}/src/cli/main.cpp LIBS gamma_deps
  cxxopts::cxxopts OPTIONS ${GAMMA_WARNINGS} PCH_FROM gamma_lib)
target_link_libraries(gamma PRIVATE gamma_cli)

if(GAMMA_FUZZ)
  # One libFuzzer binary; GAMMA_FUZZ_TARGET names the format (tests/fuzz/targets.cpp).
  add_executable(gamma_fuzz ${CMAKE_SOURCE_DIR}/tests/fuzz/fuzz_main.cpp
    ${CMAKE_SOURCE_DIR}/tests/fuzz/targets.cpp)
  target_link_libraries(gamma_fuzz PRIVATE gamma_lib gamma_deps)
  target_link_options(gamma_fuzz PRIVATE -fsanitize=fuzzer)
  return()
endif()

# ---- tests -----------------------------------------------------------------
enable_testing()
find_package(GTest REQUIRED)
file(GLOB GAMMA_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*.cpp)
# The fuzz targets, for the replay of their corpus (tests/test_fuzz_corpus.cpp).
list(APPEND GAMMA_TEST_SOURCES ${CMAKE_SOURCE_DIR}/tests/fuzz/targets.cpp)
add_executable(gamma_tests)
gamma_add_sources(gamma_tests SOURCES ${GAMMA_TEST_SOURCES} LIBS gamma_deps GTest::gtest
  OPTIONS ${GAMMA_WARNINGS} PCH_FROM gamma_lib
  DEFINITIONS GAMMA_SOURCE_DIR="${CMAKE_SOURCE_DIR}" GAMMA_CLI_PATH="$<TARGET_FILE:gamma>")
target_link_libraries(gamma_tests PRIVATE gamma_cli gamma_lib GTest::gtest_main PkgConfig::HTTPLIB PNG::PNG)
add_dependencies(gamma_tests gamma)
include(GoogleTest)
# Labels from tests/labels.txt (gtest filters, one line per label): slow, integration, and the
# rest unit; `ctest -L unit` is the fast subset, plain ctest runs everything.
file(STRINGS ${CMAKE_SOURCE_DIR}/tests/labels.txt GAMMA_TEST_LABEL_LINES REGEX "^(slow|integration):")
foreach(line IN LISTS GAMMA_TEST_LABEL_LINES)
  string(REGEX REPLACE "^([a-z]+): *(.*)$" "\\1" label "${line}")
  string(REGEX REPLACE "^([a-z]+): *(.*)$" "\\2" filter "${line}")
  set(GAMMA_TESTS_${label} "${filter}")
endforeach()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/labels.txt)
gtest_discover_tests(gamma_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "${GAMMA_TESTS_slow}"
  PROPERTIES TIMEOUT 300 LABELS slow)
gtest_discover_tests(gamma_tests DISCOVERY_TIMEOUT 60
  TEST_FILTER "${GAMMA_TESTS_integration}-${GAMMA_TESTS_slow}"
  PROPERTIES TIMEOUT 300 LABELS integration)
gtest_discover_tests(gamma_tests DISCOVERY_TIMEOUT 60
  TEST_FILTER "*-${GAMMA_TESTS_slow}:${GAMMA_TESTS_integration}"
  PROPERTIES TIMEOUT 300 LABELS unit)

# ---- benchmarks (not tests: run by hand, figures go in notes) ---------------
find_package(benchmark REQUIRED)
file(GLOB GAMMA_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/*.cpp)
add_executable(gamma_bench)
gamma_add_sources(gamma_bench SOURCES ${GAMMA_BENCH_SOURCES} LIBS gamma_deps benchmark::benchmark
  OPTIONS ${GAMMA_WARNINGS} PCH_FROM gamma_lib)
target_link_libraries(gamma_bench PRIVATE gamma_lib benchmark::benchmark)
