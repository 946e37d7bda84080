# The 1D non-local constitutive solver on SUNDIALS. Knows nothing of particles.
add_library(rheoband_continuum INTERFACE)
target_include_directories(rheoband_continuum INTERFACE ${PROJECT_SOURCE_DIR})
