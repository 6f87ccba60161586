# Sources of host/dataset.
target_sources(patchseg_host PRIVATE
  body_part_label.cpp
  label_file.cpp
  label_transfer.cpp
  dataset_index.cpp
  labeled_mesh.cpp
  dataset_check.cpp
)
