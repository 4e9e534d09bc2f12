cmake_minimum_required(VERSION 3.25)
project(sph VERSION 0.1.0 LANGUAGES C CXX DESCRIPTION "Smoothed Particle Hydrodynamics engine")

# Tests, benchmarks and the command default to ON only in a top-level build (not under add_subdirectory).
option(SPH_BUILD_TESTS "Build the GoogleTest suite (sph_tests)" ${PROJECT_IS_TOP_LEVEL})
option(SPH_BUILD_BENCH "Build the Google Benchmark micro-benchmarks (sph_bench)" ${PROJECT_IS_TOP_LEVEL})
option(SPH_BUILD_APPS "Build the sph command-line program" ${PROJECT_IS_TOP_LEVEL})
option(SPH_INSTALL "Generate the install rules (library, headers, CMake package, sph, scenes)" ${PROJECT_IS_TOP_LEVEL})
option(SPH_NATIVE "Compile for this machine's CPU (-march=native)" OFF)
option(SPH_MPI "Build the distributed run (sph_mpi: MPI ranks, Zoltan's partition) and its tests; needs OpenMPI and Zoltan" OFF)
option(SPH_FUZZ "Build the libFuzzer targets sph_fuzz_scene and sph_fuzz_hdf5 (clang; fuzz/README.md)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# With SPH_MPI the whole build takes the parallel HDF5 (the ranks of a distributed run write each file together:
# Debian's libhdf5-openmpi-dev, installed beside the serial libhdf5-dev). Turning the option on or off in a configured
# tree finds HDF5 again; only io/ and the two tests that include hdf5.h see its headers, so only they recompile.
if(SPH_MPI)
    set(HDF5_PREFER_PARALLEL ON)
    find_package(MPI REQUIRED COMPONENTS C)
endif()
if(NOT SPH_HDF5_FOUND_FOR_MPI STREQUAL "${SPH_MPI}")
    get_cmake_property(_sph_cached CACHE_VARIABLES)
    foreach(_sph_variable IN LISTS _sph_cached)
        if(_sph_variable MATCHES "^HDF5_(C_COMPILER_EXECUTABLE|C_LIBRARY_.*)$")
            unset(${_sph_variable} CACHE)
        endif()
    endforeach()
endif()
find_package(HDF5 REQUIRED COMPONENTS C)
if(SPH_MPI AND NOT HDF5_IS_PARALLEL)
    message(FATAL_ERROR "SPH_MPI=ON needs the parallel HDF5 (found the serial one: ${HDF5_C_LIBRARY_hdf5}): install "
                        "libhdf5-openmpi-dev (tools/setup.sh --mpi), then configure again")
endif()
set(SPH_HDF5_FOUND_FOR_MPI "${SPH_MPI}" CACHE INTERNAL "SPH_MPI when HDF5 was last found")
find_package(tomlplusplus REQUIRED)
find_package(Qhull REQUIRED) # the convex-hull shell (search/convex_hull_shell.cpp): Debian's libqhull-dev

# ---- the static library ------------------------------------------------------------------------------
file(GLOB SPH_SOURCES CONFIGURE_DEPENDS
    core/*.cpp kernels/*.cpp search/*.cpp physics/*.cpp physics/*/*.cpp verification/*.cpp integrators/*.cpp engine/*.cpp io/*.cpp scenes/*.cpp)
add_library(sph STATIC ${SPH_SOURCES})
add_library(sph::sph ALIAS sph)
target_compile_features(sph PUBLIC cxx_std_20)
target_include_directories(sph PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_compile_definitions(sph PUBLIC SPH_VERSION="${PROJECT_VERSION}")
target_link_libraries(sph PUBLIC OpenMP::OpenMP_CXX Eigen3::Eigen)
# HDF5 is private (io/ alone includes it; a static library's consumers still link it): switching between the serial
# and the parallel HDF5 recompiles io/ only. The parallel hdf5.h includes mpi.h.
target_link_libraries(sph PRIVATE HDF5::HDF5)
if(SPH_MPI)
    target_link_libraries(sph PRIVATE MPI::MPI_C)
    target_compile_definitions(sph PRIVATE OMPI_SKIP_MPICXX=1)
endif()
target_link_libraries(sph PUBLIC tomlplusplus::tomlplusplus)
target_link_libraries(sph PRIVATE Qhull::qhull_r) # a static library: consumers link it too (sphConfig finds it)
target_compile_options(sph PRIVATE -Wall -Wextra -Wpedantic)
# Value-safe: the results stay IEEE-exact; sqrt need not set errno and selects may be if-converted, which lets the
# pair and kernel loops inline sqrt and vectorise. (No -ffast-math.)
target_compile_options(sph PRIVATE -fno-math-errno -fno-trapping-math)
# Searches compare distances at the support radius bit for bit across variants: no FMA contraction there.
file(GLOB SPH_SEARCH_SOURCES CONFIGURE_DEPENDS search/*.cpp)
set_source_files_properties(${SPH_SEARCH_SOURCES} PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# The vectorised rows (water and gas) give the same bits on every instruction set they are compiled for: no FMA.
# -Wno-psabi: the kernels' always-inlined functions take and return 64-byte lanes outside the AVX-512 pragma; GCC notes
# the ABI such a call would have, though no call is ever made.
set_source_files_properties(physics/water/continuity_momentum.cpp physics/gas/gas_lanes.cpp physics/common/pair_lanes.cpp
    physics/water/water_lanes.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off;-Wno-psabi")
if(SPH_NATIVE)
    target_compile_options(sph PUBLIC -march=native)
endif()

# ---- tests ----------------------------------------------------------------------------------------------
if(SPH_BUILD_TESTS)
    enable_testing()
    find_package(GTest REQUIRED)
    file(GLOB_RECURSE SPH_TEST_SOURCES CONFIGURE_DEPENDS tests/*.cpp)
    list(FILTER SPH_TEST_SOURCES EXCLUDE REGEX "/tests/mpi/") # sph_mpi_tests, under mpirun (SPH_MPI)
    add_executable(sph_tests ${SPH_TEST_SOURCES})
    target_link_libraries(sph_tests PRIVATE sph::sph GTest::gtest GTest::gtest_main)
    # -Wno-restrict: GCC 12 false positive on std::string concatenation (GCC bug 105329).
    target_compile_options(sph_tests PRIVATE -Wall -Wextra -Wpedantic -Wno-restrict)
    # The tests that read files through HDF5 themselves; sph links it for all.
    set(SPH_TEST_HDF5_SOURCES tests/io/atomic_write_test.cpp tests/io/snapshot_writer_test.cpp)
    set_property(SOURCE ${SPH_TEST_HDF5_SOURCES} APPEND PROPERTY INCLUDE_DIRECTORIES
                 "$<TARGET_PROPERTY:HDF5::HDF5,INTERFACE_INCLUDE_DIRECTORIES>")
    if(SPH_MPI)
        set_property(SOURCE ${SPH_TEST_HDF5_SOURCES} APPEND PROPERTY INCLUDE_DIRECTORIES
                     "$<TARGET_PROPERTY:MPI::MPI_C,INTERFACE_INCLUDE_DIRECTORIES>")
        set_property(SOURCE ${SPH_TEST_HDF5_SOURCES} APPEND PROPERTY COMPILE_DEFINITIONS OMPI_SKIP_MPICXX=1)
    endif()
    target_compile_definitions(sph_tests PRIVATE SPH_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    include(GoogleTest)
    # Passive waiting: OpenMP threads that spin slow every test badly when the machine is shared.
    gtest_discover_tests(sph_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2;OMP_WAIT_POLICY=PASSIVE")
endif()

# ---- benchmarks -------------------------------------------------------------------------------------
if(SPH_BUILD_BENCH)
    find_package(benchmark REQUIRED)
    find_package(nanoflann QUIET)
    file(GLOB SPH_BENCH_SOURCES CONFIGURE_DEPENDS bench/*.cpp)
    add_executable(sph_bench ${SPH_BENCH_SOURCES})
    target_link_libraries(sph_bench PRIVATE sph::sph benchmark::benchmark)
    target_compile_options(sph_bench PRIVATE -Wall -Wextra -Wpedantic)
    target_compile_definitions(sph_bench PRIVATE SPH_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}") # the built-in scenes
    if(nanoflann_FOUND)
        target_link_libraries(sph_bench PRIVATE nanoflann::nanoflann)
        target_compile_definitions(sph_bench PRIVATE SPH_HAVE_NANOFLANN=1)
    endif()
endif()

# ---- the sph command ----------------------------------------------------------------------------------------
if(SPH_BUILD_APPS)
    find_package(CLI11 REQUIRED)
    file(GLOB SPH_APP_SOURCES CONFIGURE_DEPENDS apps/*.cpp)
    list(REMOVE_ITEM SPH_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/apps/distributed_run.cpp) # SPH_MPI only
    add_executable(sph_app ${SPH_APP_SOURCES})
    set_target_properties(sph_app PROPERTIES OUTPUT_NAME sph)
    target_link_libraries(sph_app PRIVATE sph::sph CLI11::CLI11)
    # -Wno-restrict: GCC 12 false positive on std::string concatenation (GCC bug 105329), as for the tests.
    target_compile_options(sph_app PRIVATE -Wall -Wextra -Wpedantic -Wno-restrict)
    # Built-in scenes: this source tree's scenes/, with <exe dir>/../scenes as the fallback (an installed tree).
    target_compile_definitions(sph_app PRIVATE SPH_SCENES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenes")
    if(SPH_BUILD_TESTS)
        # End to end: run, output files, the plot script, exit codes of bad input, list and info.
        add_test(NAME sph_command COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/apps/sph_cli_test.sh
                 $<TARGET_FILE:sph_app> ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/sph_command_test)
        set_tests_properties(sph_command PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2;OMP_WAIT_POLICY=PASSIVE")
        # Checkpoints, SIGTERM (exit 130) and --restart to a bit-identical end; refused restarts and output places.
        add_test(NAME sph_restart COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/apps/sph_restart_test.sh
                 $<TARGET_FILE:sph_app> ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/sph_restart_test)
        set_tests_properties(sph_restart PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2;OMP_WAIT_POLICY=PASSIVE")
        # The estimate: sph info without building, refusals of what cannot fit (faked limits), --force, phase lines.
        add_test(NAME sph_resources COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/apps/sph_resources_test.sh
                 $<TARGET_FILE:sph_app> ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/sph_resources_test)
        set_tests_properties(sph_resources PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2;OMP_WAIT_POLICY=PASSIVE")
        # Every command a shipped scene's header gives: its --set groups accepted (and built when small), its analysis
        # commands naming a script, the scene's default output directory and options the script has.
        add_test(NAME scene_header_commands COMMAND /usr/bin/python3
                 ${CMAKE_CURRENT_SOURCE_DIR}/tests/apps/scene_header_commands_test.py $<TARGET_FILE:sph_app>
                 ${CMAKE_CURRENT_SOURCE_DIR})
        set_tests_properties(scene_header_commands PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2;OMP_WAIT_POLICY=PASSIVE")
        # The lecture's comparisons (tools/lecture_compare.py, docs/lecture.md): every variant still parses and builds.
        add_test(NAME lecture_variants COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/lecture_compare.py
                 --sph $<TARGET_FILE:sph_app> --check)
        set_tests_properties(lecture_variants PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2;OMP_WAIT_POLICY=PASSIVE")
        # The corrections compared (tools/lecture_corrections.py, docs/lecture.md): every form and spacing still builds.
        add_test(NAME lecture_corrections_variants COMMAND /usr/bin/python3
                 ${CMAKE_CURRENT_SOURCE_DIR}/tools/lecture_corrections.py --sph $<TARGET_FILE:sph_app> --check)
        set_tests_properties(lecture_corrections_variants PROPERTIES ENVIRONMENT
                             "OMP_NUM_THREADS=2;OMP_WAIT_POLICY=PASSIVE")
        # The tensile-instability remedies (tools/lecture_tensile.py, docs/lecture.md): every variant still builds.
        add_test(NAME lecture_tensile_variants COMMAND /usr/bin/python3
                 ${CMAKE_CURRENT_SOURCE_DIR}/tools/lecture_tensile.py --sph $<TARGET_FILE:sph_app> --check)
        set_tests_properties(lecture_tensile_variants PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2;OMP_WAIT_POLICY=PASSIVE")
    endif()
endif()

# ---- the distributed run: sph_mpi on top of sph, and its tests under mpirun -------------------------------------------
if(SPH_MPI)
    include(cmake/SphMpi.cmake)
endif()

# ---- fuzz targets (libFuzzer, clang) -------------------------------------------------------------------------------
if(SPH_FUZZ)
    include(cmake/SphFuzz.cmake)
endif()

# ---- API documentation: `cmake --build build --target docs` (Doxygen, when found) -> build-docs/api/html ------------
find_package(Doxygen QUIET)
if(DOXYGEN_FOUND AND PROJECT_IS_TOP_LEVEL)
    add_custom_target(docs COMMAND Doxygen::doxygen ${CMAKE_CURRENT_SOURCE_DIR}/Doxyfile
                      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} COMMENT "API documentation -> build-docs/api/html")
endif()

# ---- install: library, headers, the exported CMake package (find_package(sph)), the command, the scenes -------------
if(SPH_INSTALL)
    include(cmake/SphInstall.cmake)
endif()
