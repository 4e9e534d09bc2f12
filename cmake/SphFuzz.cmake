# libFuzzer targets (SPH_FUZZ=ON; needs clang, e.g. CC=clang CXX=clang++): sph_fuzz_scene (the scene parser) and
# sph_fuzz_hdf5 (the snapshot and checkpoint readers), with AddressSanitizer and UndefinedBehaviorSanitizer; the
# library is instrumented for coverage (-fsanitize=fuzzer-no-link). Commands in fuzz/README.md.
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer")
set(CMAKE_REQUIRED_LINK_OPTIONS "-fsanitize=fuzzer")
check_cxx_source_compiles(
    "#include <cstdint>
     #include <cstddef>
     extern \"C\" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }"
    SPH_HAVE_LIBFUZZER)
unset(CMAKE_REQUIRED_FLAGS)
unset(CMAKE_REQUIRED_LINK_OPTIONS)
if(NOT SPH_HAVE_LIBFUZZER)
    message(FATAL_ERROR "SPH_FUZZ=ON needs a compiler with libFuzzer (-fsanitize=fuzzer): configure with "
                        "CC=clang CXX=clang++ (clang 14 is installed), or leave SPH_FUZZ off")
endif()
set(SPH_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
target_compile_options(sph PRIVATE -fsanitize=fuzzer-no-link ${SPH_FUZZ_SANITIZERS})
target_link_options(sph INTERFACE -fsanitize=address,undefined)
foreach(target scene hdf5)
    add_executable(sph_fuzz_${target} fuzz/${target}_fuzzer.cpp)
    target_link_libraries(sph_fuzz_${target} PRIVATE sph::sph)
    target_compile_options(sph_fuzz_${target} PRIVATE -fsanitize=fuzzer ${SPH_FUZZ_SANITIZERS})
    target_link_options(sph_fuzz_${target} PRIVATE -fsanitize=fuzzer ${SPH_FUZZ_SANITIZERS})
endforeach()
# clang wants the instruction set enabled for a whole file where GCC accepts intrinsics in per-function targets
# (the AVX2/AVX-512 kernels of these files): the fuzz build enables them for the files. The fuzzers never run those
# loops, but the build is then for x86-64 CPUs with AVX-512 (like this project's machine).
file(GLOB SPH_ISA_SOURCES physics/water/continuity_momentum.cpp search/candidate_scan*.cpp)
set_property(SOURCE ${SPH_ISA_SOURCES} APPEND PROPERTY COMPILE_OPTIONS -mavx512f -mavx512bw -mavx512vl -mavx2 -mfma)
