# coupling/: constitutive fits (test_fit).
add_rheoband_test(test_fit SOURCES test_fit.cpp LIBS rheoband_coupling)
add_rheoband_test(test_surface_data SOURCES test_surface_data.cpp LIBS rheoband_coupling)
add_rheoband_test(test_output_folder SOURCES test_output_folder.cpp LIBS rheoband_coupling)
# The command and the plotting script end to end, and bad input at the command line.
if(TARGET rheoband)
  add_test(NAME fit_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fit_cli.sh $<TARGET_FILE:rheoband>
                                ${PROJECT_SOURCE_DIR}/examples/plot_flowcurve.py)
  set_tests_properties(fit_cli PROPERTIES LABELS unit TIMEOUT 120)
endif()
if(RHEOBAND_OBSERVABLES)
  add_rheoband_test(test_prediction_vs_measurement SOURCES test_prediction_vs_measurement.cpp
                    LIBS rheoband_coupling)
  add_rheoband_test(test_band_fraction SOURCES test_band_fraction.cpp LIBS rheoband_coupling)
  add_rheoband_test(test_lammps_export SOURCES test_lammps_export.cpp LIBS rheoband_coupling)
endif()
# The paper-parameter checks on synthetic campaigns with known verdicts.
add_rheoband_test(test_paper_checks SOURCES test_paper_checks.cpp LIBS rheoband_coupling)
add_rheoband_test(test_paper_campaign SOURCES test_paper_campaign.cpp LIBS rheoband_coupling)
add_rheoband_test(test_final_frame SOURCES test_final_frame.cpp LIBS rheoband_coupling)
