# A program using PatchSeg as an installed package:
#   cmake -S examples -B build-example -DCMAKE_PREFIX_PATH=<PatchSeg's prefix>
#   cmake --build build-example
#   build-example/part_areas scan.obj [scan.ply]
cmake_minimum_required(VERSION 3.25)
project(PatchSegExample LANGUAGES CXX)

find_package(PatchSeg 0.1 CONFIG REQUIRED)

add_executable(part_areas part_areas.cpp)
target_compile_features(part_areas PRIVATE cxx_std_17)
target_link_libraries(part_areas PRIVATE PatchSeg::patchseg)
