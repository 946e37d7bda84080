add_rheoband_test(continuum_flow_curve_test SOURCES flow_curve_test.cpp LIBS rheoband_continuum)
add_rheoband_test(continuum_steady_test SOURCES steady_test.cpp LIBS rheoband_continuum)
add_rheoband_test(continuum_transient_test SOURCES transient_test.cpp LIBS rheoband_continuum)
add_rheoband_test(continuum_hard_cases_test SOURCES hard_cases_test.cpp LIBS rheoband_continuum)
add_rheoband_test(continuum_two_field_test SOURCES two_field_test.cpp LIBS rheoband_continuum)
add_rheoband_test(continuum_spectral_test SOURCES spectral_test.cpp
                  LIBS rheoband_continuum SUNDIALS::nvecserial)

# The scene reader and flow-curve files live in coupling/ (continuum_scene.cpp).
if(TARGET rheoband_coupling)
  add_rheoband_test(continuum_scene_test SOURCES continuum_scene_test.cpp LIBS rheoband_coupling)
endif()

# Examples with answer files: `rheoband predict` on each scene of examples/continuum/.
if(TARGET rheoband)
  foreach(example cubic bump surface)
    add_test(NAME continuum_example_${example}
             COMMAND ${CMAKE_COMMAND} -DRHEOBAND=$<TARGET_FILE:rheoband>
                     -DSCENE=${PROJECT_SOURCE_DIR}/examples/continuum/${example}.toml
                     -DANSWER=${PROJECT_SOURCE_DIR}/examples/continuum/${example}.answer.json
                     -DOUT=${CMAKE_CURRENT_BINARY_DIR}/example_${example}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/check_answer.cmake)
    set_tests_properties(continuum_example_${example} PROPERTIES LABELS unit)
  endforeach()
endif()

# Bad input through the command line: exit status 2 and a one-line error naming the key.
# Each case: scene|assignment|key (from_file.toml has a fitted curve with a data range).
if(TARGET rheoband)
  foreach(case "cubic|continuum.kappa=-1|continuum.kappa" "cubic|continuum.height=0|continuum.height"
          "from_file|continuum.rate=20.0|continuum.rate"
          "cubic|continuum.flow_curve.delta=-1|continuum.flow_curve.delta"
          "cubic|continuum.kappa_form=\"laplace\"|continuum.kappa_form"
          "surface|continuum.phi=0.9|continuum.phi" "surface|continuum.kappa_phi=-1|continuum.kappa_phi"
          "surface|continuum.model=\"three_field\"|continuum.model"
          "cubic|continuum.model=\"two_field\"|continuum.model"
          "cubic|continuum.phi=0.6|continuum.phi")
    string(REPLACE "|" ";" parts "${case}")
    list(GET parts 0 scene)
    list(GET parts 1 assignment)
    list(GET parts 2 key)
    # The surface scene's cases carry its name (its keys also have cases on the cubic).
    if(scene STREQUAL "surface")
      string(MAKE_C_IDENTIFIER "surface_${key}" name)
    else()
      string(MAKE_C_IDENTIFIER "${key}" name)
    endif()
    add_test(NAME continuum_cli_error_${name}
             COMMAND ${CMAKE_COMMAND} -DRHEOBAND=$<TARGET_FILE:rheoband>
                     -DSCENE=${PROJECT_SOURCE_DIR}/examples/continuum/${scene}.toml
                     "-DSET=${assignment}" -DKEY=${key}
                     -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_error
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.cmake)
    set_tests_properties(continuum_cli_error_${name} PROPERTIES LABELS unit)
  endforeach()
endif()
