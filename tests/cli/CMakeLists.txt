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

# LAMMPS as the engine of large runs (export, import); needs stock LAMMPS and mpirun.
find_program(RHEOBAND_LMP lmp)
find_program(RHEOBAND_MPIRUN mpirun)
if(RHEOBAND_OBSERVABLES AND RHEOBAND_LMP AND RHEOBAND_MPIRUN)
  add_test(NAME cli_lammps_roundtrip
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lammps_roundtrip.sh $<TARGET_FILE:rheoband>
                   ${RHEOBAND_LMP} ${RHEOBAND_MPIRUN} ${CMAKE_CURRENT_SOURCE_DIR}/lammps_import_peer.py)
  set_tests_properties(cli_lammps_roundtrip PROPERTIES LABELS unit TIMEOUT 300)
  add_test(NAME cli_lammps_vs_engine
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lammps_vs_engine.sh $<TARGET_FILE:rheoband>
                   ${RHEOBAND_LMP} ${RHEOBAND_MPIRUN})
  set_tests_properties(cli_lammps_vs_engine PROPERTIES LABELS validation TIMEOUT 1800)
  add_test(NAME cli_paper_banding_export
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/paper_banding_export.sh $<TARGET_FILE:rheoband>
                   ${RHEOBAND_LMP} ${PROJECT_SOURCE_DIR}/examples/paper_banding.toml)
  set_tests_properties(cli_paper_banding_export PROPERTIES LABELS unit TIMEOUT 300)
endif()

# Ensembles over MPI: the single process's files under mpirun -n 2 and an oversubscribed -n 3.
get_property(rheoband_have_mpi GLOBAL PROPERTY RHEOBAND_HAVE_MPI)
if(rheoband_have_mpi AND RHEOBAND_MPIRUN)
  add_test(NAME cli_mpi_ensemble
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_ensemble.sh $<TARGET_FILE:rheoband> ${RHEOBAND_MPIRUN})
  set_tests_properties(cli_mpi_ensemble PROPERTIES LABELS unit TIMEOUT 600)
endif()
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
