# libFuzzer targets, one per reader. With PATCHSEG_FUZZ (clang) each
# target links libFuzzer's main and is run by scripts/fuzz.sh; in every other
# build the same source links replay_main.cpp, and one CTest test per target
# re-runs its seed corpus (corpus/<name>/) and every input that once crashed
# it (regressions/<name>/).

# patchseg_add_fuzz_target(<name> LIBS <targets>): fuzz_<name> from <name>_fuzz.cpp.
function(patchseg_add_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  set(target fuzz_${name})
  if(PATCHSEG_FUZZ)
    add_executable(${target} ${name}_fuzz.cpp)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    set(replay_args -runs=0)
  else()
    add_executable(${target} ${name}_fuzz.cpp replay_main.cpp)
    set(replay_args)
  endif()
  target_link_libraries(${target} PRIVATE ${ARG_LIBS})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  patchseg_warnings(${target})
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set(regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  add_test(NAME fuzz:${name} COMMAND ${target} ${replay_args} ${corpus} ${regressions})
endfunction()

foreach(name obj off ply stl labels dataset)
  patchseg_add_fuzz_target(${name} LIBS PatchSeg::host)
endforeach()
patchseg_add_fuzz_target(cache LIBS PatchSeg::pipeline)
patchseg_add_fuzz_target(body LIBS PatchSeg::pipeline)
patchseg_add_fuzz_target(checkpoint LIBS PatchSeg::nn)

# Regenerates the binary seeds (cache entries, checkpoint) with the library's
# writers: fuzz_write_seeds tests/fuzz/corpus. Not a test.
if(NOT PATCHSEG_FUZZ)
  add_executable(fuzz_write_seeds write_seeds.cpp)
  target_link_libraries(fuzz_write_seeds PRIVATE PatchSeg::pipeline)
  target_include_directories(fuzz_write_seeds PRIVATE ${PROJECT_SOURCE_DIR})
  patchseg_warnings(fuzz_write_seeds)
endif()
