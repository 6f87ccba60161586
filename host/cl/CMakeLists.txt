# Sources of host/cl (kernel_source.cpp belongs to the patchseg_kernels target).
target_sources(patchseg_host PRIVATE
  cl_check.cpp
  device_selection.cpp
  device_context.cpp
  program_cache.cpp
  smoke_kernel.cpp
)

# Per-device CLBlast tuning store and the reader of CLBlast's tuner output.
target_sources(patchseg_host PRIVATE clblast_tuning.cpp clblast_tuner_output.cpp)
set_property(SOURCE clblast_tuning.cpp TARGET_DIRECTORY patchseg_host APPEND PROPERTY COMPILE_DEFINITIONS
             PATCHSEG_TUNING_SOURCE_DIR="${PROJECT_SOURCE_DIR}/tuning")
