# `cmake --install`: the static library, the public headers, the `sph` command, the built-in scenes and an exported
# CMake package (sphConfig.cmake, sphConfigVersion.cmake, sphTargets.cmake) under <prefix>/lib/cmake/sph.
#
#   <prefix>/lib/libsph.a
#   <prefix>/include/sph/{core,kernels,search,physics,verification,integrators,engine,io,scenes}/*.hpp
#       the same relative layout as the source tree: a consumer includes "engine/simulation.hpp" whether it uses the
#       installed package (the include directory is <prefix>/include/sph) or add_subdirectory.
#   <prefix>/bin/sph, <prefix>/share/sph/scenes/<group>/*.toml (found by the installed `sph` as <exe dir>/../share/sph/scenes)
#   <prefix>/lib/cmake/sph/
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(SPH_INSTALL_INCLUDEDIR "${CMAKE_INSTALL_INCLUDEDIR}/sph")
set(SPH_INSTALL_SCENESDIR "${CMAKE_INSTALL_DATADIR}/sph/scenes")
set(SPH_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/sph")

target_include_directories(sph PUBLIC $<INSTALL_INTERFACE:${SPH_INSTALL_INCLUDEDIR}>)
install(TARGETS sph EXPORT sphTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY core kernels search physics verification integrators engine io scenes
        DESTINATION ${SPH_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(DIRECTORY scenes/ DESTINATION ${SPH_INSTALL_SCENESDIR} FILES_MATCHING PATTERN "*.toml")
if(TARGET sph_app)
    install(TARGETS sph_app RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

install(EXPORT sphTargets NAMESPACE sph:: FILE sphTargets.cmake DESTINATION ${SPH_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/sphConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/sphConfig.cmake
    INSTALL_DESTINATION ${SPH_INSTALL_CMAKEDIR}
    PATH_VARS SPH_INSTALL_INCLUDEDIR SPH_INSTALL_SCENESDIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/sphConfigVersion.cmake
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/sphConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/sphConfigVersion.cmake
        DESTINATION ${SPH_INSTALL_CMAKEDIR})
