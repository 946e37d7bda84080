# Fuzz targets (libFuzzer), one per parser; built with RHEOBAND_FUZZ=ON and clang (the `fuzz`
# preset). Each is a ctest labelled `fuzz` that runs it for RHEOBAND_FUZZ_SECONDS on its corpus
# (tests/fuzz/corpus/NAME, seeded from the test fixtures; new inputs go to the build folder).
# A crash is a finding: its input goes into tests/fuzz/regressions/NAME as a fixture.
set(RHEOBAND_FUZZ_SECONDS 60 CACHE STRING "seconds per fuzz target in the fuzz ctest")
set(fuzz_targets scene lammps_dump gsd checkpoint flow_curve_json surface_json)
foreach(name ${fuzz_targets})
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(fuzz_${name} PRIVATE rheoband_coupling rheoband_warnings)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set(found ${CMAKE_CURRENT_BINARY_DIR}/found/${name})
  file(MAKE_DIRECTORY ${found})
  add_test(NAME fuzz_${name}
    COMMAND fuzz_${name} -max_total_time=${RHEOBAND_FUZZ_SECONDS} -rss_limit_mb=2048 -timeout=10
            -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/crash_${name}_
            ${found} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT 600 RUN_SERIAL TRUE)
  # every regression input, once: each must give a result or a one-line refusal
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    add_test(NAME fuzz_regressions_${name}
      COMMAND fuzz_${name} -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    set_tests_properties(fuzz_regressions_${name} PROPERTIES LABELS fuzz)
  endif()
endforeach()
