# Observables of structure, dynamics and bands; viewer exports and the LAMMPS dump reader.
# Compiled into the engine library, but each is a separate class the run calls only on request.
target_sources(rheoband_particle PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/structure_factor.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/non_affine_dynamics.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/flow_profiles.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/band_analysis.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/band_density.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cavity_profile.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/snapshot_export.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/lammps_dump_reader.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/gsd_reader.cpp
)
target_link_libraries(rheoband_particle PUBLIC PkgConfig::FFTW3 PRIVATE Eigen3::Eigen)
