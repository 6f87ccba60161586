# host/core: errors and their messages, atomic files, the binary container, bundled data, progress lines, stage timings.
patchseg_host_module(core
  SOURCES
    atomic_file.cpp
    binary_container.cpp
    bundled_data.cpp
    message_text.cpp
    progress_meter.cpp
    stage_timings.cpp
  LINK PUBLIC OpenMP::OpenMP_CXX PRIVATE nlohmann_json::nlohmann_json)
