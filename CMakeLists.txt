cmake_minimum_required(VERSION 3.20)
project(fcplan VERSION 0.1.0 LANGUAGES CXX)

# Release is the default: the benchmark figures and the demo are only meaningful optimised.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(FCPLAN_BUILD_TESTS "Build the unit tests" ${PROJECT_IS_TOP_LEVEL})
option(FCPLAN_BUILD_BENCH "Build the Google Benchmark micro-benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(FCPLAN_BUILD_APPS "Build the fcplan command line" ON)
option(FCPLAN_WERROR "Treat warnings as errors" OFF)
option(FCPLAN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FCPLAN_FUZZ "Build the libFuzzer targets (needs clang)" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nanoflann REQUIRED)
find_package(TBB REQUIRED)

set(FCPLAN_WARNINGS -Wall -Wextra -Wpedantic -Wno-unused-parameter)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 reports false -Wrestrict positives inside libstdc++'s string concatenation (GCC bug 105329).
  list(APPEND FCPLAN_WARNINGS -Wno-restrict)
endif()
if(FCPLAN_WERROR)
  list(APPEND FCPLAN_WARNINGS -Werror)
endif()
if(FCPLAN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- core library: algorithms only, no I/O, no logging ----------------------------------------
# Each stage folder is globbed, so adding a file to a stage needs no edit here.
file(GLOB_RECURSE FCPLAN_CORE_SOURCES CONFIGURE_DEPENDS
  src/core/*.cpp src/geometry/*.cpp src/skeleton/*.cpp src/viewpoints/*.cpp
  src/planning/*.cpp src/trajectory/*.cpp src/eval/*.cpp src/pipeline/*.cpp src/scenes/*.cpp src/mission/*.cpp)
add_library(fcplan ${FCPLAN_CORE_SOURCES})
add_library(fcplan::fcplan ALIAS fcplan)
target_include_directories(fcplan PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# liblbfgs (Debian liblbfgs-dev) ships no CMake config: found by name, for the trajectory optimiser.
find_library(LBFGS_LIBRARY NAMES lbfgs REQUIRED)
find_path(LBFGS_INCLUDE_DIR NAMES lbfgs.h REQUIRED)
target_link_libraries(fcplan PUBLIC Eigen3::Eigen TBB::tbb PRIVATE nanoflann::nanoflann ${LBFGS_LIBRARY})
target_include_directories(fcplan PRIVATE ${LBFGS_INCLUDE_DIR})
target_compile_options(fcplan PRIVATE ${FCPLAN_WARNINGS})
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  # `#pragma omp simd` only (no OpenMP runtime): lets a few exact integer-valued sums vectorise.
  target_compile_options(fcplan PRIVATE -fopenmp-simd)
endif()
target_compile_definitions(fcplan PUBLIC FCPLAN_VERSION="${PROJECT_VERSION}")
# The pipeline runs the stages that exist and names the ones that do not (issue 2): a stage exists
# once its entry point's source file does.
foreach(stage_file viewpoints/generate_viewpoints planning/planner trajectory/optimise)
  string(REGEX REPLACE "/.*" "" stage "${stage_file}")
  string(TOUPPER "${stage}" STAGE)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/src/${stage_file}.cpp")
    target_compile_definitions(fcplan PUBLIC FCPLAN_HAVE_${STAGE}=1)
  else()
    target_compile_definitions(fcplan PUBLIC FCPLAN_HAVE_${STAGE}=0)
  endif()
endforeach()

# ---- io library: readers, writers, config files, mission export ---------------------------------
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(liblzf REQUIRED)
find_package(assimp REQUIRED)
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MINIZIP REQUIRED IMPORTED_TARGET minizip)  # KMZ (zip) mission files
file(GLOB_RECURSE FCPLAN_IO_SOURCES CONFIGURE_DEPENDS src/io/*.cpp)
add_library(fcplan_io ${FCPLAN_IO_SOURCES})
add_library(fcplan::io ALIAS fcplan_io)
target_include_directories(fcplan_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(fcplan_io PUBLIC fcplan nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp liblzf::liblzf assimp::assimp ${GeographicLib_LIBRARIES} PkgConfig::MINIZIP)
target_include_directories(fcplan_io PRIVATE ${GeographicLib_INCLUDE_DIRS})
target_compile_options(fcplan_io PRIVATE ${FCPLAN_WARNINGS})
include(cmake/viewer.cmake)  # view.html's page template, bundled from viewer/ into fcplan_io

# Where the shared benchmark data lives (never copied into the repository).
set(FCPLAN_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared" CACHE PATH "The shared/ folder with scenes and references")

if(FCPLAN_BUILD_APPS)
  find_package(CLI11 REQUIRED)
  find_package(spdlog REQUIRED)
  file(GLOB FCPLAN_APP_SOURCES CONFIGURE_DEPENDS apps/fcplan/*.cpp)
  add_executable(fcplan_cli ${FCPLAN_APP_SOURCES})
  set_target_properties(fcplan_cli PROPERTIES OUTPUT_NAME fcplan)
  target_link_libraries(fcplan_cli PRIVATE fcplan fcplan_io CLI11::CLI11 spdlog::spdlog)
  target_compile_options(fcplan_cli PRIVATE ${FCPLAN_WARNINGS})
  target_compile_definitions(fcplan_cli PRIVATE FCPLAN_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endif()

if(FCPLAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(viewer)  # the viewer's browser tests
endif()
if(FCPLAN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(FCPLAN_FUZZ)
  add_subdirectory(fuzz)
endif()

# ---- install and export: find_package(fcplan) gives fcplan::fcplan and fcplan::io --------------
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS fcplan fcplan_io EXPORT fcplanTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
set_target_properties(fcplan_io PROPERTIES EXPORT_NAME io)
install(DIRECTORY include/fcplan DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
if(FCPLAN_BUILD_APPS)
  install(TARGETS fcplan_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(EXPORT fcplanTargets NAMESPACE fcplan:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fcplan)
configure_package_config_file(cmake/fcplanConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/fcplanConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fcplan)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/fcplanConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/fcplanConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/fcplanConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fcplan)
