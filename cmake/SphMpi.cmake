# The distributed run (SPH_MPI=ON): the static library sph_mpi (distributed/) on top of sph, with OpenMPI, Zoltan and
# the parallel HDF5 (Debian: libopenmpi-dev openmpi-bin libtrilinos-zoltan-dev libhdf5-openmpi-dev; `tools/setup.sh
# --mpi`), and sph_mpi_tests, which ctest runs under mpirun on 1, 2, 3 and 4 ranks (tests/mpi/).
find_package(MPI REQUIRED COMPONENTS C)
# Zoltan's own CMake package names the static Scotch libraries it was built with, which its -dev package does not
# pull in: the shared library and the header are found directly.
find_path(SPH_ZOLTAN_INCLUDE_DIR zoltan.h PATH_SUFFIXES trilinos REQUIRED)
find_library(SPH_ZOLTAN_LIBRARY NAMES trilinos_zoltan zoltan REQUIRED)

file(GLOB SPH_MPI_SOURCES CONFIGURE_DEPENDS distributed/*.cpp)
add_library(sph_mpi STATIC ${SPH_MPI_SOURCES})
add_library(sph::sph_mpi ALIAS sph_mpi)
target_link_libraries(sph_mpi PUBLIC sph::sph MPI::MPI_C PRIVATE ${SPH_ZOLTAN_LIBRARY} HDF5::HDF5)
target_include_directories(sph_mpi PRIVATE ${SPH_ZOLTAN_INCLUDE_DIR})
target_compile_definitions(sph_mpi PUBLIC OMPI_SKIP_MPICXX=1 SPH_MPI=1)
target_compile_options(sph_mpi PRIVATE -Wall -Wextra -Wpedantic -Wno-restrict)

# `sph run` under mpirun: the command gains the distributed run (apps/distributed_run.cpp).
if(TARGET sph_app)
    target_sources(sph_app PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/apps/distributed_run.cpp)
    target_link_libraries(sph_app PRIVATE sph::sph_mpi)
endif()

if(SPH_BUILD_TESTS)
    file(GLOB SPH_MPI_TEST_SOURCES CONFIGURE_DEPENDS tests/mpi/*.cpp)
    add_executable(sph_mpi_tests ${SPH_MPI_TEST_SOURCES})
    target_link_libraries(sph_mpi_tests PRIVATE sph::sph_mpi GTest::gtest)
    target_compile_options(sph_mpi_tests PRIVATE -Wall -Wextra -Wpedantic -Wno-restrict)
    target_compile_definitions(sph_mpi_tests PRIVATE SPH_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    # One thread per rank: the ranks share the 2 cores. --oversubscribe: more ranks than cores; as root in CI. The
    # ranks are local: plm=isolated launches them without an ssh client, and no single-copy (CMA) transfers, which a
    # container's ptrace rules may forbid.
    foreach(ranks 1 2 3 4)
        add_test(NAME mpi_ranks_${ranks}
                 COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe --allow-run-as-root ${MPIEXEC_NUMPROC_FLAG} ${ranks}
                         $<TARGET_FILE:sph_mpi_tests>)
        set_tests_properties(mpi_ranks_${ranks} PROPERTIES TIMEOUT 180
                             ENVIRONMENT
                             "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=PASSIVE;OMPI_MCA_plm=isolated;OMPI_MCA_btl_vader_single_copy_mechanism=none")
    endforeach()
    if(TARGET sph_app) # `sph run` under mpirun: the same snapshots as one process; refusals said once
        add_test(NAME mpi_sph_run COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/apps/sph_mpi_run_test.sh
                 $<TARGET_FILE:sph_app> ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR}/sph_mpi_run_test)
        set_tests_properties(mpi_sph_run PROPERTIES TIMEOUT 600)
    endif()
endif()

if(SPH_BUILD_BENCH)
    # Time per step, distributed or in one process (docs/distributed.md, strong scaling): a measurement, not a test.
    add_executable(sph_mpi_bench bench/mpi/distributed_steps.cpp)
    target_link_libraries(sph_mpi_bench PRIVATE sph::sph_mpi)
    target_compile_definitions(sph_mpi_bench PRIVATE SPH_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endif()
