target_sources(patchseg_host PRIVATE
  atomic_file.cpp
  binary_container.cpp
  bundled_data.cpp
  progress_meter.cpp
)
