# The 1D non-local constitutive solver on SUNDIALS. Knows nothing of particles.
add_library(rheoband_continuum
  flow_curve.cpp
  equal_area.cpp
  profile_analysis.cpp
  steady.cpp
  transient.cpp
  periodic.cpp
  spectral.cpp
  fast_nvector.cpp
  periodic_band.cpp
  surface.cpp
  two_field.cpp
  two_field_steady.cpp
  two_field_transient.cpp
)
target_include_directories(rheoband_continuum PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/..>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/rheoband>)
set_target_properties(rheoband_continuum PROPERTIES EXPORT_NAME continuum)
target_link_libraries(rheoband_continuum
  PRIVATE SUNDIALS::kinsol SUNDIALS::ida SUNDIALS::cvode SUNDIALS::nvecserial
          SUNDIALS::sunmatrixband SUNDIALS::sunlinsolband SUNDIALS::sunmatrixsparse
          SUNDIALS::sunlinsolklu SUNDIALS::sunlinsolspgmr SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense
          PkgConfig::FFTW3 Eigen3::Eigen
          $<BUILD_INTERFACE:rheoband_warnings>)
