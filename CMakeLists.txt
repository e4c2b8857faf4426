cmake_minimum_required(VERSION 3.22)
project(galio VERSION 0.1.0 LANGUAGES C CXX)

# Release unless the caller asks for something else; never forced.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# One warnings setting shared by every target of the project.
add_library(galio_warnings INTERFACE)
target_compile_options(galio_warnings INTERFACE -Wall -Wextra -Wpedantic -Wno-unused-parameter)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(Ceres 2.1 REQUIRED)
find_package(embree 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS EGL OpenGL)
find_library(GEOGRAPHICLIB_LIBRARY NAMES GeographicLib REQUIRED)
find_library(MUJOCO_LIBRARY NAMES mujoco REQUIRED)
# libpcap reads and writes VLP-16 captures (drivers/velodyne); no CMake package of its own.
find_library(PCAP_LIBRARY NAMES pcap REQUIRED)
find_path(PCAP_INCLUDE_DIR pcap/pcap.h REQUIRED)
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
# Cairo draws the report's figures: text, anti-aliased lines and fills in one well-kept
# library, instead of hand-written glyphs. Used by report/ only (no CMake package; pkg-config).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

# Headers are included from the repository root: #include "estimator/spline/se3_spline.h".
add_subdirectory(common)
add_subdirectory(evaluation)
add_subdirectory(estimator)
add_subdirectory(sensor_models)
add_subdirectory(report)
add_subdirectory(sim)
add_subdirectory(drivers)
add_subdirectory(apps)
add_subdirectory(closed_loop)
add_subdirectory(sweep)
add_subdirectory(maps)

# libFuzzer targets (fuzz/), clang only; ci/fuzz.sh configures and runs them.
option(GALIO_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang)" OFF)
if(GALIO_FUZZ)
  add_subdirectory(fuzz)
endif()

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
