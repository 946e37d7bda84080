# coupling/: constitutive fits (test_fit).
add_rheoband_test(test_fit SOURCES test_fit.cpp LIBS rheoband_coupling)
