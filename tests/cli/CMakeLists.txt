# The command line, through scripts that run the rheoband program: bad input gives a one-line
# error naming the key, exit status 2; results, signals and SIMD paths as documented.
function(add_cli_test name script timeout)
  add_test(NAME ${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script} $<TARGET_FILE:rheoband>)
  set_tests_properties(${name} PROPERTIES LABELS unit TIMEOUT ${timeout})
endfunction()

add_cli_test(cli_bad_input bad_input.sh 120)
add_cli_test(cli_shear_summary shear_summary.sh 300)
add_cli_test(cli_surface_grid surface_grid.sh 300)
if(RHEOBAND_OBSERVABLES)
  add_cli_test(cli_pipeline_tiny pipeline_tiny.sh 300)
  add_cli_test(cli_pipeline_surface pipeline_surface.sh 300)
endif()
add_cli_test(cli_simd_paths simd_paths.sh 300)
add_cli_test(cli_output_folder output_folder.sh 300)
add_cli_test(cli_signals signals.sh 300)
if(RHEOBAND_OBSERVABLES)
  add_test(NAME cli_output_folder_commands
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/output_folder_commands.sh $<TARGET_FILE:rheoband>
            ${PROJECT_SOURCE_DIR}/tests/observables/fixtures)
  set_tests_properties(cli_output_folder_commands PROPERTIES LABELS unit TIMEOUT 600)
  add_test(NAME cli_hostile_input
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hostile_input.sh $<TARGET_FILE:rheoband>
            ${PROJECT_SOURCE_DIR}/tests/observables/fixtures)
  set_tests_properties(cli_hostile_input PROPERTIES LABELS unit TIMEOUT 300)
endif()
