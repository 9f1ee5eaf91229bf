# SPDX-License-Identifier: MIT
# lesdem: header-only C++20 library for coupled LES-DEM simulation.
cmake_minimum_required(VERSION 3.25)
project(lesdem VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Header-only C++20 library for coupled LES-DEM of grains in turbulent flow")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(FeatureSummary)

option(LESDEM_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(LESDEM_BUILD_EXAMPLES "Build the examples" ${PROJECT_IS_TOP_LEVEL})
option(LESDEM_BUILD_BENCH "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(LESDEM_BUILD_DOCS "Add the docs target (Doxygen API reference)" ${PROJECT_IS_TOP_LEVEL})

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP)
find_package(PkgConfig)
if(PkgConfig_FOUND)
  pkg_check_modules(FFTW3 IMPORTED_TARGET fftw3)
endif()

set(_lesdem_fftw_default OFF)
if(TARGET PkgConfig::FFTW3)
  set(_lesdem_fftw_default ON)
endif()
set(_lesdem_omp_default OFF)
if(OpenMP_CXX_FOUND)
  set(_lesdem_omp_default ON)
endif()
option(LESDEM_WITH_FFTW "Use FFTW3 for the pressure solver (Eigen's FFT otherwise)" ${_lesdem_fftw_default})
option(LESDEM_WITH_OPENMP "Parallelise loops with OpenMP" ${_lesdem_omp_default})
# Off unless asked: the serial build never looks for MPI.
option(LESDEM_WITH_MPI "Distributed runs: parallel::Mpi and the slab pressure solver (MPI, FFTW-MPI)" OFF)

add_library(lesdem INTERFACE)
add_library(lesdem::lesdem ALIAS lesdem)
target_compile_features(lesdem INTERFACE cxx_std_20)
file(GLOB_RECURSE _lesdem_headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/lesdem/*.hpp)
target_sources(lesdem INTERFACE FILE_SET HEADERS BASE_DIRS include FILES ${_lesdem_headers})
target_link_libraries(lesdem INTERFACE Eigen3::Eigen)
# The contact kernels vectorise across contacts (core/simd.hpp): GCC and Clang vectorise sqrt
# only when it need not set errno (no numerical code reads it), and Eigen's own 2-wide code
# for 3-vectors would block vectorising the loop around them.
target_compile_options(lesdem INTERFACE $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang,AppleClang>:-fno-math-errno>)
target_compile_definitions(lesdem INTERFACE EIGEN_UNALIGNED_VECTORIZE=0)

if(LESDEM_WITH_OPENMP)
  if(NOT OpenMP_CXX_FOUND)
    message(FATAL_ERROR "LESDEM_WITH_OPENMP=ON but OpenMP was not found")
  endif()
  target_link_libraries(lesdem INTERFACE OpenMP::OpenMP_CXX)
  target_compile_definitions(lesdem INTERFACE LESDEM_HAS_OPENMP=1)
endif()
if(LESDEM_WITH_FFTW)
  if(NOT TARGET PkgConfig::FFTW3)
    message(FATAL_ERROR "LESDEM_WITH_FFTW=ON but fftw3 was not found by pkg-config (apt-get install libfftw3-dev)")
  endif()
  target_link_libraries(lesdem INTERFACE PkgConfig::FFTW3)
  target_compile_definitions(lesdem INTERFACE LESDEM_HAS_FFTW3=1)
endif()
if(LESDEM_WITH_MPI)
  # The distributed pressure solver is FFTW's MPI interface: MPI without FFTW has no use yet.
  if(NOT LESDEM_WITH_FFTW)
    message(FATAL_ERROR "LESDEM_WITH_MPI=ON needs LESDEM_WITH_FFTW=ON (the slab pressure solver uses FFTW-MPI)")
  endif()
  set(MPI_CXX_SKIP_MPICXX ON)  # lesdem calls MPI's C API: the deprecated C++ binding headers stay out
  find_package(MPI COMPONENTS CXX)
  if(NOT MPI_CXX_FOUND)
    message(FATAL_ERROR "LESDEM_WITH_MPI=ON but MPI was not found (apt-get install libopenmpi-dev openmpi-bin)")
  endif()
  # Debian's libfftw3-mpi-dev ships no pkg-config file: the library and header by name.
  find_library(LESDEM_FFTW3_MPI_LIBRARY fftw3_mpi)
  find_path(LESDEM_FFTW3_MPI_INCLUDE_DIR fftw3-mpi.h)
  if(NOT LESDEM_FFTW3_MPI_LIBRARY OR NOT LESDEM_FFTW3_MPI_INCLUDE_DIR)
    message(FATAL_ERROR "LESDEM_WITH_MPI=ON but fftw3_mpi was not found (apt-get install libfftw3-mpi-dev)")
  endif()
  if(NOT LESDEM_FFTW3_MPI_INCLUDE_DIR IN_LIST CMAKE_CXX_IMPLICIT_INCLUDE_DIRECTORIES)
    target_include_directories(lesdem SYSTEM INTERFACE ${LESDEM_FFTW3_MPI_INCLUDE_DIR})
  endif()
  target_link_libraries(lesdem INTERFACE MPI::MPI_CXX ${LESDEM_FFTW3_MPI_LIBRARY})
  target_compile_definitions(lesdem INTERFACE LESDEM_HAS_MPI=1)
endif()

# Header-alone check: `all_verify_interface_header_sets` compiles every header of the file set
# in its own translation unit (a missing #include fails there). Off by default; .ci/run uses it.
option(LESDEM_FUZZ "Build the libFuzzer harnesses of the readers (bench/fuzz; clang)" OFF)
# A full build of the tests (CI's sanitizer build) takes ~2.3 x less compiler time when an
# area's files share one translation unit: they instantiate the same scene types.
option(LESDEM_UNITY_TESTS "Compile each test executable's files as one translation unit" OFF)
option(LESDEM_VERIFY_HEADERS "Add all_verify_interface_header_sets (each header compiled alone)" OFF)
if(LESDEM_VERIFY_HEADERS)
  set_property(TARGET lesdem PROPERTY VERIFY_INTERFACE_HEADER_SETS ON)
endif()

add_feature_info(FFTW3 LESDEM_WITH_FFTW "FFTW3 backend for the pressure solver")
add_feature_info(OpenMP LESDEM_WITH_OPENMP "OpenMP parallel loops")
add_feature_info(MPI LESDEM_WITH_MPI "MPI communicator and FFTW-MPI slab pressure solver")

# Install + export so that find_package(lesdem) works from another project.
install(TARGETS lesdem EXPORT lesdemTargets FILE_SET HEADERS)
install(EXPORT lesdemTargets NAMESPACE lesdem:: DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/lesdem)
configure_package_config_file(cmake/lesdemConfig.cmake.in
  ${PROJECT_BINARY_DIR}/lesdemConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/lesdem)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/lesdemConfigVersion.cmake
  COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
install(FILES ${PROJECT_BINARY_DIR}/lesdemConfig.cmake ${PROJECT_BINARY_DIR}/lesdemConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/lesdem)

# Warnings for our own targets only (never pushed onto consumers).
add_library(lesdem_warnings INTERFACE)
target_compile_options(lesdem_warnings INTERFACE -Wall -Wextra -Wpedantic)

# Examples first, so that tests can run their smoke presets (if(TARGET lesdem-xyz)).
if(LESDEM_BUILD_TESTS)
  enable_testing()
endif()
if(LESDEM_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(LESDEM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(LESDEM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# The timings over MPI ranks are plain programs (no Google Benchmark): built with MPI.
if(LESDEM_WITH_MPI)
  add_subdirectory(bench/mpi)
endif()

if(LESDEM_FUZZ)
  add_subdirectory(bench/fuzz)
endif()

if(LESDEM_BUILD_DOCS)
  add_subdirectory(docs)
endif()

if(PROJECT_IS_TOP_LEVEL)
  feature_summary(WHAT ENABLED_FEATURES DISABLED_FEATURES)
endif()
