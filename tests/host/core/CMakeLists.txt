patchseg_add_test(test_core SOURCES
  process_choice_test.cpp
)
