# Observables: each against an analytic case or an independent computation.
add_rheoband_test(test_observables_structure_factor SOURCES test_structure_factor.cpp LIBS rheoband_particle)
add_rheoband_test(test_observables_non_affine SOURCES test_non_affine_dynamics.cpp LIBS rheoband_particle fmt::fmt)
add_rheoband_test(test_observables_profiles SOURCES test_flow_profiles.cpp LIBS rheoband_particle)
add_rheoband_test(test_observables_bands SOURCES test_band_analysis.cpp LIBS rheoband_particle)
add_rheoband_test(test_observables_band_density SOURCES test_band_density.cpp LIBS rheoband_particle)
add_rheoband_test(test_observables_cavities SOURCES test_cavity_profile.cpp LIBS rheoband_particle)
add_rheoband_test(test_observables_export SOURCES test_snapshot_export.cpp LIBS rheoband_particle fmt::fmt)
target_compile_definitions(test_observables_export PRIVATE
  RHEOBAND_OBS_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")

# The command line on the fixture: summary keys, the partial identity, the GSD round trip.
add_test(NAME observables_analyze_cli
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_analyze.py $<TARGET_FILE:rheoband>
          ${CMAKE_CURRENT_SOURCE_DIR}/fixtures ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(observables_analyze_cli PROPERTIES LABELS unit)
