# Benchmarks print figures (JSON); CI builds them but runs no timing assertion.
foreach(dir particle observables continuum)
  if(dir STREQUAL "observables" AND NOT RHEOBAND_OBSERVABLES)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
