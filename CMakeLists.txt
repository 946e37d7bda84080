cmake_minimum_required(VERSION 3.22)
project(rheoband VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(RHEOBAND_WERROR "Treat compiler warnings as errors" OFF)
option(RHEOBAND_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(RHEOBAND_SANITIZE_THREAD "Build with ThreadSanitizer (the engine's thread team)" OFF)
option(RHEOBAND_BUILD_TESTS "Build the test suite" ON)
option(RHEOBAND_BUILD_BENCH "Build the benchmarks" ON)
option(RHEOBAND_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; the fuzz preset)" OFF)
option(RHEOBAND_NATIVE "Also compile the engine's non-kernel loops for the build machine's CPU (-march=native; the binary then runs only on CPUs like it)" OFF)

# No contraction into FMA anywhere: every SIMD path of the engine (scalar, AVX2, AVX-512) gives
# the same numbers, and a vectorized loop the same bits as a scalar one (the compiler never
# reorders the per-particle sums without -ffast-math).
add_compile_options(-ffp-contract=off)

# One warning set for every target of the project (not for third-party code).
add_library(rheoband_warnings INTERFACE)
target_compile_options(rheoband_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual -Wnull-dereference
  $<$<BOOL:${RHEOBAND_WERROR}>:-Werror>
  # sqrt without the errno branch; IEEE results are unchanged (no -ffast-math).
  -fno-math-errno)
if(RHEOBAND_SANITIZE)
  target_compile_options(rheoband_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(rheoband_warnings INTERFACE -fsanitize=address,undefined)
endif()
if(RHEOBAND_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "RHEOBAND_FUZZ needs clang (libFuzzer): configure with the fuzz preset")
  endif()
  # every library instrumented for coverage and AddressSanitizer; the targets add the fuzzer main
  add_compile_options(-fsanitize=fuzzer-no-link,address -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address)
endif()
if(RHEOBAND_SANITIZE_THREAD)
  target_compile_options(rheoband_warnings INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(rheoband_warnings INTERFACE -fsanitize=thread)
endif()

# Dependencies: all from Debian packages (scripts/install-deps.sh).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Threads REQUIRED)
set(HDF5_PREFER_PARALLEL OFF)
find_package(HDF5 REQUIRED COMPONENTS C)
if(HDF5_IS_PARALLEL)
  message(FATAL_ERROR "rheoband needs the serial HDF5 library; CMake found the parallel one")
endif()
find_package(SUNDIALS 6 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

include(GNUInstallDirs)  # the install directories the targets' include paths name
add_subdirectory(particle)
add_subdirectory(continuum)
add_subdirectory(coupling)

# Install: the program, the three libraries with their headers under include/rheoband, the
# plotting scripts `rheoband plot` runs, and a CMake package (find_package(rheoband CONFIG)
# gives rheoband::particle, rheoband::continuum, rheoband::coupling).
include(CMakePackageConfigHelpers)
set(RHEOBAND_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/rheoband)
install(TARGETS rheoband_particle rheoband_continuum rheoband_coupling EXPORT rheobandTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS rheoband RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY particle continuum coupling DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rheoband
  FILES_MATCHING PATTERN "*.hpp" PATTERN "cli" EXCLUDE)
install(FILES examples/plot_pipeline.py examples/plot_flowcurve.py
  DESTINATION ${CMAKE_INSTALL_DATADIR}/rheoband)
install(EXPORT rheobandTargets NAMESPACE rheoband:: DESTINATION ${RHEOBAND_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/rheobandConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/rheobandConfig.cmake INSTALL_DESTINATION ${RHEOBAND_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/rheobandConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/rheobandConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/rheobandConfigVersion.cmake DESTINATION ${RHEOBAND_INSTALL_CMAKEDIR})

if(RHEOBAND_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(RHEOBAND_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(RHEOBAND_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
