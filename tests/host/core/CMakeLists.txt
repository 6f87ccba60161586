patchseg_add_test(test_core SOURCES
  named_values_test.cpp
  bundled_data_test.cpp
)
