# Consumer example 2: builds a simulation in code (no scene file) and steps it with a callback.
#   cmake -S examples/in_code -B build-ex2 -DCMAKE_PREFIX_PATH=<sph install prefix>    (the installed package)
#   cmake -S examples/in_code -B build-ex2 -DSPH_SOURCE_DIR=<sph source tree>          (add_subdirectory)
cmake_minimum_required(VERSION 3.25)
project(sph_in_code_example LANGUAGES CXX)

set(SPH_SOURCE_DIR "" CACHE PATH "sph source tree to add with add_subdirectory (empty: find_package(sph))")
if(SPH_SOURCE_DIR)
    add_subdirectory(${SPH_SOURCE_DIR} sph)
else()
    find_package(sph REQUIRED)
endif()

add_executable(in_code main.cpp)
target_link_libraries(in_code PRIVATE sph::sph)
