# The quick validation checks (label unit: about 2 CPU minutes on one core) and the slow ones
# (label validation, not in CI). Both run the engine through coupling/validate.hpp.
add_rheoband_test(validation_quick_test SOURCES test_validation_quick.cpp LIBS rheoband_coupling)
add_rheoband_test(validation_full_test SOURCES test_validation_full.cpp LIBS rheoband_coupling
                  LABEL validation)
