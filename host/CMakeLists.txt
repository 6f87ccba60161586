# The host library: everything from reading a mesh to the grids fed to the
# network, one static library per module folder (PatchSeg::host_<module>),
# each linking only the modules it includes, so a call from a module into one
# above it fails to link (and tests/layout/check_layers.sh names the include).
# PatchSeg::host is all of them.

# patchseg_host_module(<name> SOURCES <files> LINK <target_link_libraries arguments>)
function(patchseg_host_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LINK" ${ARGN})
  add_library(patchseg_host_${name} STATIC ${ARG_SOURCES})
  add_library(PatchSeg::host_${name} ALIAS patchseg_host_${name})
  target_include_directories(patchseg_host_${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(patchseg_host_${name} ${ARG_LINK})
  patchseg_warnings(patchseg_host_${name})
endfunction()

# In dependency order: each module uses only modules before it.
set(PATCHSEG_HOST_MODULES core mesh cl geodesic geometry patch param raster grid_maps descriptors dataset eval render)
add_library(patchseg_host INTERFACE)
add_library(PatchSeg::host ALIAS patchseg_host)
foreach(module ${PATCHSEG_HOST_MODULES})
  add_subdirectory(${module})
  target_link_libraries(patchseg_host INTERFACE PatchSeg::host_${module})
endforeach()
set(PATCHSEG_HOST_MODULES ${PATCHSEG_HOST_MODULES} PARENT_SCOPE)
