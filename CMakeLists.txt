cmake_minimum_required(VERSION 3.22)
project(stratadem VERSION 0.1.0 LANGUAGES C CXX)  # C: HDF5's C component needs it

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)  # KokkosConfig warns and forces it OFF otherwise
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(STRATADEM_ENABLE_TESTS "Build the GoogleTest suite" ON)
option(STRATADEM_ENABLE_BENCH "Build the Google Benchmark programs" ON)
option(STRATADEM_NATIVE "Compile for the host CPU (-march=native; the release and bench presets): with -ffp-contract=off the results are the bits of a generic x86-64 build" OFF)
option(STRATADEM_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(STRATADEM_ENABLE_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; the fuzz preset)" OFF)

# ---- Kokkos: Debian's 3.4.1 (Serial) or any 4.x a user points Kokkos_ROOT at -------------------
# No version in find_package: Kokkos 4.x's config declares SameMajorVersion compatibility and would
# turn down a "3.4" request; check the minimum by hand instead.
find_package(Kokkos REQUIRED CONFIG)
if(Kokkos_VERSION VERSION_LESS 3.4)
  message(FATAL_ERROR "stratadem needs Kokkos >= 3.4 (found ${Kokkos_VERSION} at ${Kokkos_DIR})")
endif()
# Debian's TriBITS config points the imported target at the non-existent /usr/lib/include; patch only
# when the path really is missing, so a correct install is left alone.
get_target_property(_kk_inc Kokkos::kokkos INTERFACE_INCLUDE_DIRECTORIES)
if(_kk_inc AND NOT EXISTS "${_kk_inc}")
  find_path(KOKKOS_HEADER_DIR Kokkos_Core.hpp HINTS ${Kokkos_INCLUDE_DIRS} PATH_SUFFIXES trilinos REQUIRED)
  set_target_properties(Kokkos::kokkos PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${KOKKOS_HEADER_DIR}")
  message(STATUS "stratadem: patched Kokkos::kokkos include path to ${KOKKOS_HEADER_DIR}")
endif()
message(STATUS "stratadem: Kokkos ${Kokkos_VERSION}, devices: ${Kokkos_DEVICES}")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.9 REQUIRED)
find_package(NLopt REQUIRED)  # libnlopt-cxx-dev: NLopt::nlopt with nlopt.hpp (stratadem lab calibrate)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo cairo-png cairo-svg)
find_package(Git QUIET)

# ---- common compile settings ------------------------------------------------------------------------
add_library(stratadem_options INTERFACE)
target_compile_features(stratadem_options INTERFACE cxx_std_17)
target_compile_options(stratadem_options INTERFACE -Wall -Wextra
  # sqrt without errno lets gcc vectorise the pair loop; it changes no result (never use -ffast-math)
  -fno-math-errno
  # no fused multiply-add contraction: a -march=native (AVX2/AVX-512) build then gives the bits of the
  # baseline x86-64 build, which has no FMA (and an aarch64 build, where gcc would contract, does too)
  -ffp-contract=off)
if(STRATADEM_NATIVE)
  target_compile_options(stratadem_options INTERFACE -march=native)
endif()
if(STRATADEM_SANITIZE)
  target_compile_options(stratadem_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(stratadem_options INTERFACE -fsanitize=address,undefined)
endif()

# Git revision for provenance, refreshed on every build.
add_custom_target(stratadem_revision
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/generated/stratadem_revision.hpp
          -DGIT=${GIT_EXECUTABLE} -P ${CMAKE_SOURCE_DIR}/scripts/revision.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/stratadem_revision.hpp)

add_subdirectory(core)
add_subdirectory(kernels)
add_subdirectory(repro)
add_subdirectory(experiments)
if(STRATADEM_ENABLE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(STRATADEM_ENABLE_BENCH)
  add_subdirectory(bench)
endif()
if(STRATADEM_ENABLE_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()

# ---- cmake --install: the program, the scene files, the plotting scripts and the Python package ------
#   PREFIX/bin/stratadem
#   PREFIX/share/stratadem/experiments/{fault_fold,lab,stability,verify}/   (relative includes kept)
#   PREFIX/share/stratadem/scripts/*.py   (the figures the program draws through python3)
#   PREFIX/share/stratadem/python/stratadem/ and python/examples/   (sys.path.insert(0, PREFIX/share/stratadem/python))
include(GNUInstallDirs)
install(TARGETS stratadem RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY experiments/fault_fold experiments/lab experiments/stability experiments/verify
        DESTINATION ${CMAKE_INSTALL_DATADIR}/stratadem/experiments)
install(DIRECTORY scripts/ DESTINATION ${CMAKE_INSTALL_DATADIR}/stratadem/scripts
        FILES_MATCHING PATTERN "*.py" PATTERN "python" EXCLUDE PATTERN "fuzz" EXCLUDE PATTERN "__pycache__" EXCLUDE)
install(DIRECTORY scripts/python/stratadem scripts/python/examples DESTINATION ${CMAKE_INSTALL_DATADIR}/stratadem/python
        PATTERN "__pycache__" EXCLUDE)
