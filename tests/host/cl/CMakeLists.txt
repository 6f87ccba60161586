patchseg_add_test(test_host_cl SOURCES
  cl_check_test.cpp
  device_selection_test.cpp
  program_cache_test.cpp
  build_diagnostics_test.cpp
  buffer_test.cpp
  smoke_kernel_test.cpp
)

# Without any OpenCL platform, `patchseg devices` must fail with a clear
# DeviceError (exit code 4) that says what was searched.
if(TARGET patchseg)
  add_test(NAME test_host_cl:devices_without_platform
           COMMAND ${CMAKE_COMMAND} -E env OCL_ICD_VENDORS=${CMAKE_CURRENT_BINARY_DIR}/no_vendors
                   $<TARGET_FILE:patchseg> devices)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/no_vendors)
  set_tests_properties(test_host_cl:devices_without_platform PROPERTIES
                       PASS_REGULAR_EXPRESSION "no OpenCL platform found.*searching")
  # Every device lists its properties and passes the smoke kernel.
  add_test(NAME test_host_cl:devices_command COMMAND $<TARGET_FILE:patchseg> devices)
  set_tests_properties(test_host_cl:devices_command PROPERTIES
                       PASS_REGULAR_EXPRESSION "compute units:.*max allocation:.*smoke kernel: +pass"
                       FAIL_REGULAR_EXPRESSION "FAIL")
endif()

# The per-device CLBlast tuning store (host/cl/clblast_tuning.hpp).
patchseg_add_test(test_clblast_tuning SOURCES clblast_tuning_test.cpp)
