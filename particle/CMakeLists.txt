# The MD engine. Knows nothing of scenes, the continuum model or the command line.
add_library(rheoband_particle
  system_params.cpp
  initial_state.cpp
  neighbor_list.cpp
  simulation.cpp
  block_average.cpp
  h5md_writer.cpp
  checkpoint.cpp
  durable_file.cpp
  interrupt.cpp
  shear_run.cpp
  progress.cpp
  thread_team.cpp
  simd_path.cpp
  simd_kernels_scalar.cpp
  simd_kernels_avx2.cpp
  simd_kernels_avx512.cpp
)
# One binary for any x86-64: the hot kernels are built once per instruction set, each file for its
# own target, and the engine picks one at start-up from cpuid (simd_path.hpp). Nothing else is
# built for more than the baseline, so an installed binary runs on any CPU of the architecture.
set_source_files_properties(simd_kernels_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2")
set_source_files_properties(simd_kernels_avx512.cpp PROPERTIES COMPILE_OPTIONS
  "-mavx2;-mavx512f;-mavx512vl")
target_include_directories(rheoband_particle PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/rheoband>)
set_target_properties(rheoband_particle PROPERTIES EXPORT_NAME particle)
target_link_libraries(rheoband_particle PUBLIC OpenMP::OpenMP_CXX Threads::Threads HDF5::HDF5
  PRIVATE $<BUILD_INTERFACE:rheoband_warnings> fmt::fmt)
# Opt-in (RHEOBAND_NATIVE): the engine's other loops for the build machine's CPU; the binary then
# runs only on CPUs like it. Not the observables: GCC 12 warns falsely inside its AVX-512 headers
# when Eigen code is built so.
if(RHEOBAND_NATIVE)
  set_source_files_properties(simulation.cpp neighbor_list.cpp initial_state.cpp shear_run.cpp
    PROPERTIES COMPILE_OPTIONS -march=native)
endif()
# Observables of structure, dynamics and bands live in their own folder.
option(RHEOBAND_OBSERVABLES "Build the observables folder" ON)
if(RHEOBAND_OBSERVABLES AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/observables/CMakeLists.txt)
  add_subdirectory(observables)
endif()
