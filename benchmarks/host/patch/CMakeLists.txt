# The surface-mapping step for a whole mesh: speed (bench_patches) and what
# it does on the shared meshes (patch_statistics).
foreach(program bench_patches patch_statistics)
  add_executable(${program} ${program}.cpp)
  target_link_libraries(${program} PRIVATE PatchSeg::host CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_include_directories(${program} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${program} PRIVATE PATCHSEG_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
  patchseg_warnings(${program})
endforeach()
