# The command line: bad input gives a one-line error naming the key, exit status 2.
add_test(NAME cli_bad_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.sh $<TARGET_FILE:rheoband>)
set_tests_properties(cli_bad_input PROPERTIES LABELS unit TIMEOUT 120)
add_test(NAME cli_shear_summary COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/shear_summary.sh $<TARGET_FILE:rheoband>)
set_tests_properties(cli_shear_summary PROPERTIES LABELS unit TIMEOUT 300)
if(RHEOBAND_OBSERVABLES)
  add_test(NAME cli_pipeline_tiny COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pipeline_tiny.sh $<TARGET_FILE:rheoband>)
  set_tests_properties(cli_pipeline_tiny PROPERTIES LABELS unit TIMEOUT 300)
endif()
