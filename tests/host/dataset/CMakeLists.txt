patchseg_add_test(test_dataset SOURCES
  label_file_test.cpp
  label_transfer_test.cpp
  dataset_index_test.cpp
  labeled_mesh_test.cpp
  dataset_check_test.cpp
  shared_data_test.cpp
)
