# Catch2 (v2) tests; each TEST_CASE is registered with CTest by catch_discover_tests.
find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(patchseg_test_main OBJECT catch_main.cpp)
target_link_libraries(patchseg_test_main PUBLIC Catch2::Catch2 PatchSeg::runtime_settings)

# patchseg_add_test(<name> SOURCES <files> [LIBS <targets>])
# One executable per module folder; PATCHSEG_TEST_DATA points at tests/data and
# PATCHSEG_SHARED_DATA at ../shared/data (tests that need it skip when absent).
function(patchseg_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} $<TARGET_OBJECTS:patchseg_test_main>)
  target_link_libraries(${name} PRIVATE Catch2::Catch2 PatchSeg::host PatchSeg::runtime_settings PatchSeg::test_support
                        ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    PATCHSEG_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data"
    PATCHSEG_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
  patchseg_warnings(${name})
  catch_discover_tests(${name} TEST_PREFIX "${name}:" DISCOVERY_TIMEOUT 120)
  patchseg_add_gpu_path_test(${name})
endfunction()

# The GPU path in CI (label gpu_path): every network test program (test_nn*,
# so a new layer's or model's tests are covered when they land) runs whole
# once more with --device-path gpu, the choices a GPU device makes by default
# (CLBlast GEMMs, Winograd on every layer; nn/device_path.hpp), on whatever
# device the tests run on. Tests of the host BLAS keep to a CPU device
# (tests/nn/nn_test_support.hpp). The plain build only: the sanitizer build
# runs the device's own path.
function(patchseg_add_gpu_path_test name)
  if(name MATCHES "^test_nn" AND NOT PATCHSEG_SANITIZE AND NOT PATCHSEG_FUZZ)
    add_test(NAME gpu_path:${name} COMMAND ${name} --device-path gpu)
    set_tests_properties(gpu_path:${name} PROPERTIES LABELS gpu_path)
  endif()
endfunction()

foreach(module ${PATCHSEG_HOST_MODULES})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/host/${module}/CMakeLists.txt)
    add_subdirectory(host/${module})
  endif()
endforeach()
foreach(dir nn pipeline api kernels tools fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# The include rules between the layers and between host/'s modules.
add_test(NAME layout:includes_point_down
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/layout/check_layers.sh ${PROJECT_SOURCE_DIR})
# Every source file laid out as .clang-format says.
add_test(NAME layout:clang_format COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/layout/check_format.sh ${PROJECT_SOURCE_DIR})
