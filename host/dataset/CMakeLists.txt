# host/dataset: dataset layouts, label files, labels carried between elements.
patchseg_host_module(dataset
  SOURCES
    body_part_label.cpp
    label_file.cpp
    label_transfer.cpp
    dataset_index.cpp
    labeled_mesh.cpp
    dataset_check.cpp
  LINK PUBLIC PatchSeg::host_mesh)
