# Install rules and the CMake package (find_package(rlfj)); see docs/library.md.
#   cmake --install build --prefix P
# installs bin/rlfj, the libraries (static), include/rlfj/ (the public entry
# headers and every internal header they reach, paths kept), share/rlfj/
# (generated robots and robots/*.yaml) and lib/cmake/rlfj/ (rlfjConfig.cmake,
# rlfjConfigVersion.cmake, the exported targets rlfj::core, rlfj::codegen,
# rlfj::sim, rlfj::verify, rlfj::identify, ... and rlfj_add_robot).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Exported name of each library (rlfj::<name>) and an alias of the same
# spelling in this build, so that code written against the package also
# builds inside the rlfj tree.
set(RLFJ_EXPORTED_LIBRARIES
  rlfj_core core
  rlfj_codegen codegen
  rlfj_robot_modules robot_modules
  rlfj_robots robots
  rlfj_runtime runtime
  rlfj_sim sim
  rlfj_verify verify
  rlfj_identify identify)
set(RLFJ_EXPORTED_TARGETS "")
while(RLFJ_EXPORTED_LIBRARIES)
  list(POP_FRONT RLFJ_EXPORTED_LIBRARIES target name)
  # The libraries name the source root as their include directory; installed,
  # it is include/rlfj (and include, for <rlfj/...>).
  set_target_properties(${target} PROPERTIES
    EXPORT_NAME ${name}
    INTERFACE_INCLUDE_DIRECTORIES
      "$<BUILD_INTERFACE:${RLFJ_SOURCE_ROOT}>;$<BUILD_INTERFACE:${RLFJ_SOURCE_ROOT}/include>;$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>;$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/rlfj>")
  add_library(rlfj::${name} ALIAS ${target})
  list(APPEND RLFJ_EXPORTED_TARGETS ${target})
endwhile()
set_target_properties(rlfj PROPERTIES EXPORT_NAME rlfj)
add_executable(rlfj::rlfj ALIAS rlfj)

install(TARGETS ${RLFJ_EXPORTED_TARGETS} rlfj EXPORT rlfjTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The headers the public entry headers reach: follow #include "..." from
# include/rlfj/*.h through the source tree.
file(GLOB rlfj_entry_headers ${RLFJ_SOURCE_ROOT}/include/rlfj/*.h)
set(rlfj_pending ${rlfj_entry_headers})
set(rlfj_reached "")
while(rlfj_pending)
  list(POP_FRONT rlfj_pending header)
  file(STRINGS ${header} includes REGEX "^#include \"[^\"]+\"")
  foreach(line ${includes})
    string(REGEX REPLACE "^#include \"([^\"]+)\".*" "\\1" path "${line}")
    if(EXISTS ${RLFJ_SOURCE_ROOT}/${path} AND NOT path IN_LIST rlfj_reached)
      list(APPEND rlfj_reached ${path})
      list(APPEND rlfj_pending ${RLFJ_SOURCE_ROOT}/${path})
    endif()
  endforeach()
endwhile()
foreach(path ${rlfj_reached})
  get_filename_component(dir ${path} DIRECTORY)
  install(FILES ${RLFJ_SOURCE_ROOT}/${path} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rlfj/${dir})
endforeach()
install(FILES ${rlfj_entry_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rlfj)

install(DIRECTORY ${RLFJ_SOURCE_ROOT}/generated/ DESTINATION ${CMAKE_INSTALL_DATADIR}/rlfj/generated
  PATTERN "module.so" EXCLUDE PATTERN "module.json" EXCLUDE)
install(DIRECTORY ${RLFJ_SOURCE_ROOT}/robots/ DESTINATION ${CMAKE_INSTALL_DATADIR}/rlfj/robots
  FILES_MATCHING PATTERN "*.yaml")

set(RLFJ_CMAKE_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rlfj)
install(EXPORT rlfjTargets NAMESPACE rlfj:: DESTINATION ${RLFJ_CMAKE_DESTINATION})
configure_package_config_file(${RLFJ_SOURCE_ROOT}/cmake/rlfjConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/rlfjConfig.cmake INSTALL_DESTINATION ${RLFJ_CMAKE_DESTINATION})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/rlfjConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/rlfjConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/rlfjConfigVersion.cmake
  ${RLFJ_SOURCE_ROOT}/cmake/rlfjAddRobot.cmake
  ${RLFJ_SOURCE_ROOT}/cmake/rlfj_robot_registration.cc.in
  DESTINATION ${RLFJ_CMAKE_DESTINATION})
