# patchseg_embed_files(TARGET <lib> BASE_DIR <dir> FILES <a> ... HEADER <h> NAMESPACE <ns> FUNCTION <f>)
#
# Turns each text file into a string in a generated C++ source compiled into
# <lib>: `const std::map<std::string, std::string>& <ns>::<f>()` (declared in
# the project header <h>), keyed by the file's path relative to BASE_DIR.
function(patchseg_embed_files)
  cmake_parse_arguments(ARG "" "TARGET;BASE_DIR;HEADER;NAMESPACE;FUNCTION" "FILES" ${ARGN})
  set(generated ${CMAKE_CURRENT_BINARY_DIR}/${ARG_FUNCTION}.cpp)
  set(inputs)
  foreach(file IN LISTS ARG_FILES)
    list(APPEND inputs ${ARG_BASE_DIR}/${file})
  endforeach()
  add_custom_command(
    OUTPUT ${generated}
    COMMAND ${CMAKE_COMMAND} -DOUTPUT=${generated} -DBASE_DIR=${ARG_BASE_DIR}
            "-DFILES=${ARG_FILES}" -DHEADER=${ARG_HEADER} -DNAMESPACE=${ARG_NAMESPACE}
            -DFUNCTION=${ARG_FUNCTION} -P ${PROJECT_SOURCE_DIR}/cmake/PatchSegWriteKernels.cmake
    DEPENDS ${inputs} ${PROJECT_SOURCE_DIR}/cmake/PatchSegWriteKernels.cmake
    COMMENT "Embedding ${ARG_FILES}"
    VERBATIM)
  target_sources(${ARG_TARGET} PRIVATE ${generated})
endfunction()

# patchseg_embed_kernels(TARGET <lib> BASE_DIR <dir> FILES <a.cl> ...)
#
# The OpenCL C files, looked up at run time by their path relative to
# BASE_DIR (for example "raster/raster_grid.cl") through
# patchseg::cl::embedded_kernel_source. With PATCHSEG_KERNELS_FROM_DISK the
# runtime reads BASE_DIR instead, so a kernel edit needs no rebuild.
function(patchseg_embed_kernels)
  cmake_parse_arguments(ARG "" "TARGET;BASE_DIR" "FILES" ${ARGN})
  patchseg_embed_files(TARGET ${ARG_TARGET} BASE_DIR ${ARG_BASE_DIR} FILES ${ARG_FILES}
                       HEADER host/cl/embedded_kernels.hpp NAMESPACE patchseg::cl FUNCTION embedded_kernels)
  if(PATCHSEG_KERNELS_FROM_DISK)
    target_compile_definitions(${ARG_TARGET} PRIVATE PATCHSEG_KERNEL_DIR="${ARG_BASE_DIR}")
  endif()
endfunction()
