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
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()
# gold links LibTorch binaries in a fraction of a second (see docs/toolchain notes).
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_LINK_OPTIONS "-fuse-ld=gold")
check_cxx_source_compiles("int main(){return 0;}" GAMMA_HAS_GOLD)
unset(CMAKE_REQUIRED_LINK_OPTIONS)
if(GAMMA_HAS_GOLD)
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
# Data-parallel training: c10d's ProcessGroupGloo ships in libtorch; its Gloo headers and
# library come with Debian's libgloo-dev (scripts/install-deps.sh).
find_library(GLOO_LIBRARY gloo REQUIRED)
find_path(GLOO_INCLUDE_DIR gloo/config.h REQUIRED)
find_path(RECAST_INCLUDE_DIR Recast.h PATH_SUFFIXES recastnavigation REQUIRED)

# ---- the library everything links ------------------------------------------
file(GLOB_RECURSE GAMMA_LIB_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/src/core/*.cpp
  ${CMAKE_SOURCE_DIR}/src/body/*.cpp
  ${CMAKE_SOURCE_DIR}/src/data/*.cpp
  ${CMAKE_SOURCE_DIR}/src/models/*.cpp
  ${CMAKE_SOURCE_DIR}/src/train/*.cpp
  ${CMAKE_SOURCE_DIR}/src/rl/*.cpp
  ${CMAKE_SOURCE_DIR}/src/infer/*.cpp
  ${CMAKE_SOURCE_DIR}/src/scene/*.cpp)
add_library(gamma_lib STATIC ${GAMMA_LIB_SOURCES})
target_include_directories(gamma_lib PUBLIC ${CMAKE_SOURCE_DIR}/src PRIVATE ${RECAST_INCLUDE_DIR})
target_compile_options(gamma_lib PRIVATE -Wall -Wextra -Wno-unused-parameter)
target_link_libraries(gamma_lib PUBLIC torch Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json
  PRIVATE HDF5::HDF5 PNG::PNG ${MINIZIP_LIBRARY} ZLIB::ZLIB TinyGLTF::TinyGLTF
  tinyobjloader::tinyobjloader ${RECAST_LIBRARY} ${DETOUR_LIBRARY} ${GLOO_LIBRARY})

# ---- thin command-line front end -------------------------------------------
file(GLOB GAMMA_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/cli/*.cpp)
add_executable(gamma ${GAMMA_CLI_SOURCES})
target_link_libraries(gamma PRIVATE gamma_lib cxxopts::cxxopts)

# ---- tests -----------------------------------------------------------------
enable_testing()
find_package(GTest REQUIRED)
file(GLOB GAMMA_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*.cpp)
add_executable(gamma_tests ${GAMMA_TEST_SOURCES})
target_link_libraries(gamma_tests PRIVATE gamma_lib GTest::gtest_main)
target_compile_definitions(gamma_tests PRIVATE
  GAMMA_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  GAMMA_CLI_PATH="$<TARGET_FILE:gamma>")
add_dependencies(gamma_tests gamma)
include(GoogleTest)
gtest_discover_tests(gamma_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# ---- benchmarks (not tests: run by hand, figures go in notes) ---------------
find_package(benchmark REQUIRED)
file(GLOB GAMMA_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/*.cpp)
add_executable(gamma_bench ${GAMMA_BENCH_SOURCES})
target_link_libraries(gamma_bench PRIVATE gamma_lib benchmark::benchmark)
