# Runs `rheoband predict SCENE --set SET --out OUT` and requires exit status 2 with a one-line
# error on stderr that contains KEY. Usage:
#   cmake -DRHEOBAND=... -DSCENE=... -DSET=key=value -DKEY=... -DOUT=... -P expect_error.cmake
execute_process(COMMAND ${RHEOBAND} predict ${SCENE} --set ${SET} --out ${OUT}
                RESULT_VARIABLE rc OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr)
if(NOT rc EQUAL 2)
  message(FATAL_ERROR "expected exit status 2, got ${rc}: ${stderr}")
endif()
string(FIND "${stderr}" "${KEY}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "the error does not name ${KEY}: ${stderr}")
endif()
string(STRIP "${stderr}" stripped)
string(FIND "${stripped}" "\n" newline)
if(NOT newline EQUAL -1)
  message(FATAL_ERROR "the error is not one line: ${stderr}")
endif()
message(STATUS "${stripped}")
