cmake_minimum_required(VERSION 3.20)
project(fcplan VERSION 0.1.0 LANGUAGES CXX)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Release is the default of a build of fcplan itself: the benchmark figures and the demo are only
# meaningful optimised. A project that adds fcplan as a subdirectory keeps its own build type.
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(FCPLAN_BUILD_TESTS "Build the unit tests" ${PROJECT_IS_TOP_LEVEL})
option(FCPLAN_BUILD_BENCH "Build the Google Benchmark micro-benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(FCPLAN_BUILD_APPS "Build the fcplan command line" ${PROJECT_IS_TOP_LEVEL})
option(FCPLAN_PYTHON "Build the Python module fcplan (pybind11 and numpy, Debian's)" OFF)
option(FCPLAN_WERROR "Treat warnings as errors (the test build sets it)" OFF)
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
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  # clang reports a `#pragma omp simd` loop it did not vectorise (at -O1 under the sanitizers, the
  # test build) as a warning: a fact about the optimiser's pass, not about the code.
  list(APPEND FCPLAN_WARNINGS -Wno-pass-failed)
endif()
if(FCPLAN_WERROR)
  list(APPEND FCPLAN_WARNINGS -Werror)
endif()
if(FCPLAN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- the library, one target per layer ----------------------------------------------------------
# core <- geometry <- stages <- pipeline and mission; geometry <- render; io on all of them. Each
# layer sees only its own headers and those of the layers it links (a folder of links to
# include/fcplan/<dir> per layer, in the build tree), so that an include against the layering fails
# to build. Source folders are globbed: adding a file to a layer needs no edit here. Installed, the
# headers are one tree.
set(FCPLAN_LAYERS)
function(fcplan_layer layer)
  cmake_parse_arguments(L "" "" "DIRS;PUBLIC;PRIVATE" ${ARGN})
  set(include_root ${CMAKE_CURRENT_BINARY_DIR}/layers/${layer})
  file(MAKE_DIRECTORY ${include_root}/fcplan)
  set(sources)
  foreach(dir ${L_DIRS})
    file(GLOB_RECURSE dir_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${dir}/*.cpp)
    list(APPEND sources ${dir_sources})
    file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/include/fcplan/${dir} ${include_root}/fcplan/${dir} SYMBOLIC)
  endforeach()
  add_library(fcplan_${layer} ${sources})
  add_library(fcplan::${layer} ALIAS fcplan_${layer})
  set_target_properties(fcplan_${layer} PROPERTIES EXPORT_NAME ${layer})
  target_include_directories(fcplan_${layer} PUBLIC
    $<BUILD_INTERFACE:${include_root}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(fcplan_${layer} PUBLIC ${L_PUBLIC} PRIVATE ${L_PRIVATE})
  target_compile_options(fcplan_${layer} PRIVATE ${FCPLAN_WARNINGS})
  set(FCPLAN_LAYERS ${FCPLAN_LAYERS} fcplan_${layer} PARENT_SCOPE)
endfunction()

# liblbfgs (Debian liblbfgs-dev) ships no CMake config: found by name, for the trajectory optimiser.
find_library(LBFGS_LIBRARY NAMES lbfgs REQUIRED)
find_path(LBFGS_INCLUDE_DIR NAMES lbfgs.h REQUIRED)

fcplan_layer(core DIRS core PUBLIC Eigen3::Eigen TBB::tbb)
target_compile_definitions(fcplan_core PUBLIC FCPLAN_VERSION="${PROJECT_VERSION}")
fcplan_layer(geometry DIRS geometry PUBLIC fcplan_core PRIVATE nanoflann::nanoflann)
# The stages of the paper's Fig. 2, the metric, and the synthetic test worlds.
fcplan_layer(stages DIRS skeleton viewpoints planning trajectory capture eval scenes
  PUBLIC fcplan_geometry PRIVATE nanoflann::nanoflann ${LBFGS_LIBRARY})
target_include_directories(fcplan_stages PRIVATE ${LBFGS_INCLUDE_DIR})
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  # `#pragma omp simd` only (no OpenMP runtime): lets a few exact integer-valued sums vectorise.
  target_compile_options(fcplan_stages PRIVATE -fopenmp-simd)
endif()
# Flying the plan (issue 26): the trajectory as a mission's waypoints, their clearance, the vehicle
# model that times a mission; the exporters in fcplan::io build on it, and the sorties (issue 22)
# hold each one's mission within the battery.
fcplan_layer(mission DIRS mission PUBLIC fcplan_stages)
fcplan_layer(pipeline DIRS pipeline PUBLIC fcplan_stages fcplan_mission)

# fcplan::fcplan: the whole library without I/O (plan_scene and everything below it).
add_library(fcplan INTERFACE)
add_library(fcplan::fcplan ALIAS fcplan)
target_link_libraries(fcplan INTERFACE fcplan_pipeline fcplan_mission)

# ---- io: readers, writers, config files, plan folders, mission export ----------------------------
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(liblzf REQUIRED)
find_package(assimp REQUIRED)
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MINIZIP REQUIRED IMPORTED_TARGET minizip)  # KMZ (zip) mission files
include(cmake/render.cmake)  # fcplan::render (Embree): the photos of `fcplan render`
fcplan_layer(io DIRS io PUBLIC fcplan_pipeline fcplan_mission fcplan_render nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp liblzf::liblzf assimp::assimp ${GeographicLib_LIBRARIES} PkgConfig::MINIZIP PNG::PNG JPEG::JPEG)
target_include_directories(fcplan_io PRIVATE ${GeographicLib_INCLUDE_DIRS})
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

if(FCPLAN_PYTHON)
  include(cmake/python.cmake)  # the Python module (python/)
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

# ---- install and export: find_package(fcplan) gives fcplan::fcplan, fcplan::io and each layer ----
install(TARGETS fcplan ${FCPLAN_LAYERS} EXPORT fcplanTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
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
