# Consumer example 1: runs a scene file (TOML) through the library and writes its snapshots.
#   cmake -S examples/scene_file -B build-ex1 -DCMAKE_PREFIX_PATH=<sph install prefix>    (the installed package)
#   cmake -S examples/scene_file -B build-ex1 -DSPH_SOURCE_DIR=<sph source tree>          (add_subdirectory)
cmake_minimum_required(VERSION 3.25)
project(sph_scene_file_example LANGUAGES CXX)

set(SPH_SOURCE_DIR "" CACHE PATH "sph source tree to add with add_subdirectory (empty: find_package(sph))")
if(SPH_SOURCE_DIR)
    add_subdirectory(${SPH_SOURCE_DIR} sph)
else()
    find_package(sph REQUIRED)
endif()

add_executable(run_scene main.cpp)
target_link_libraries(run_scene PRIVATE sph::sph)
