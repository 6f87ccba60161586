patchseg_add_test(test_core SOURCES
  binary_container_test.cpp
  named_values_test.cpp
  bundled_data_test.cpp
  message_text_test.cpp
  atomic_file_test.cpp
  stage_timings_test.cpp
)
