add_rheoband_test(continuum_flow_curve_test SOURCES flow_curve_test.cpp LIBS rheoband_continuum)
add_rheoband_test(continuum_steady_test SOURCES steady_test.cpp LIBS rheoband_continuum)
add_rheoband_test(continuum_transient_test SOURCES transient_test.cpp LIBS rheoband_continuum)
add_rheoband_test(continuum_hard_cases_test SOURCES hard_cases_test.cpp LIBS rheoband_continuum)

# Examples with answer files: `rheoband predict` on each scene of examples/continuum/.
if(TARGET rheoband)
  foreach(example cubic bump)
    add_test(NAME continuum_example_${example}
             COMMAND ${CMAKE_COMMAND} -DRHEOBAND=$<TARGET_FILE:rheoband>
                     -DSCENE=${PROJECT_SOURCE_DIR}/examples/continuum/${example}.toml
                     -DANSWER=${PROJECT_SOURCE_DIR}/examples/continuum/${example}.answer.json
                     -DOUT=${CMAKE_CURRENT_BINARY_DIR}/example_${example}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/check_answer.cmake)
    set_tests_properties(continuum_example_${example} PROPERTIES LABELS unit)
  endforeach()
endif()
