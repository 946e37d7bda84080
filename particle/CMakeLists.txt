# The MD engine. Knows nothing of scenes, the continuum model or the command line.
add_library(rheoband_particle
  system_params.cpp
  initial_state.cpp
  neighbor_list.cpp
  simulation.cpp
  block_average.cpp
  h5md_writer.cpp
  checkpoint.cpp
  shear_run.cpp
  progress.cpp
  thread_team.cpp
)
target_include_directories(rheoband_particle PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rheoband_particle PUBLIC OpenMP::OpenMP_CXX Threads::Threads HDF5::HDF5
  PRIVATE rheoband_warnings fmt::fmt)
# Only the engine's loops (not the observables of this target): GCC 12 warns falsely inside its
# AVX-512 headers when Eigen code is built so.
if(RHEOBAND_NATIVE)
  set_source_files_properties(simulation.cpp neighbor_list.cpp initial_state.cpp shear_run.cpp
    PROPERTIES COMPILE_OPTIONS -march=native)
endif()
# Observables of structure, dynamics and bands live in their own folder.
option(RHEOBAND_OBSERVABLES "Build the observables folder" ON)
if(RHEOBAND_OBSERVABLES AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/observables/CMakeLists.txt)
  add_subdirectory(observables)
endif()
