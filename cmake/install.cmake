# `cmake --install build --prefix P` installs the libraries (P/lib), headers (P/include/ird), the
# `ird` binary (P/bin), the bundled data (P/share/ird: examples/, and web/dist when built), the
# CMake package (P/lib/cmake/ird: find_package(ird 0.2 CONFIG)) and P/lib/pkgconfig/ird.pc.
# The installed tree is relocatable: the package files and the binary find everything relative
# to themselves. tests/consumer/ builds a separate project against it (CTest: install_consumer).
include(CMakePackageConfigHelpers)

set(ird_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/ird)
if(BUILD_SHARED_LIBS AND NOT CMAKE_INSTALL_RPATH)
  file(RELATIVE_PATH ird_bin_to_lib ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
  set_target_properties(ird_cli PROPERTIES INSTALL_RPATH "$ORIGIN/${ird_bin_to_lib}")
endif()

install(TARGETS ird_core ird_grid ird_arm ird_domains ird ird_studio
        EXPORT irdTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS ird_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ird DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/include/ird/config.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ird)

# Bundled data: the example worlds, experiments and studio projects (and the library example).
install(DIRECTORY examples/ DESTINATION ${IRD_INSTALL_DATA_DIR}/examples
        FILES_MATCHING PATTERN "*.json" PATTERN "*.cpp")
if(IRD_BUILD_WEB)
  install(DIRECTORY web/dist/ DESTINATION ${IRD_INSTALL_DATA_DIR}/web/dist)
endif()

# The CMake package: targets ird::core, ird::grid, ird::arm, ird::domains, ird::studio, ird::ird.
install(EXPORT irdTargets NAMESPACE ird:: DESTINATION ${ird_cmake_dir})
configure_package_config_file(cmake/irdConfig.cmake.in ${PROJECT_BINARY_DIR}/irdConfig.cmake
                              INSTALL_DESTINATION ${ird_cmake_dir} PATH_VARS IRD_INSTALL_DATA_DIR)
# 0.x: a minor version may break the API, so 0.2 accepts 0.2.* only.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/irdConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/irdConfig.cmake ${PROJECT_BINARY_DIR}/irdConfigVersion.cmake
        DESTINATION ${ird_cmake_dir})

# pkg-config (ird.pc: the library without the studio server). The libraries are static by
# default, so what they link goes to Requires/Libs, not to the .private fields.
file(RELATIVE_PATH ird_pc_to_prefix ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
set(ird_pc_requires "eigen3 nlohmann_json")
set(ird_pc_requires_private "")
# libzip (the .npz tables): ird::core links it privately, so a static library needs it in Requires.
if(BUILD_SHARED_LIBS)
  set(ird_pc_requires_private "libzip")
else()
  string(APPEND ird_pc_requires " libzip")
endif()
if(IRD_HAVE_IPOPT)
  if(BUILD_SHARED_LIBS)
    string(APPEND ird_pc_requires_private " ipopt")
  else()
    string(APPEND ird_pc_requires " ipopt")
  endif()
endif()
set(ird_pc_libs_extra "")
if(IRD_SANITIZE)
  set(ird_pc_libs_extra " -fsanitize=address,undefined")
endif()
configure_file(cmake/ird.pc.in ${PROJECT_BINARY_DIR}/ird.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/ird.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
