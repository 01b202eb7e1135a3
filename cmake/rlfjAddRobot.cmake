# rlfj_add_robot(TARGET DESCRIPTION)
#
# Compiles the robot described by DESCRIPTION (a robots/*.yaml, relative to
# the current source directory) into TARGET (an executable or shared library)
# and registers it with the rlfj runtime, so that rlfj::FindRobot (and hence
# scenarios, Simulate, VerifyModel, ...) find it by its name. `rlfj codegen`
# runs at build time and again whenever DESCRIPTION changes; the generated
# code goes to ${CMAKE_CURRENT_BINARY_DIR}/rlfj_robots/TARGET/generated/NAME/.
set(_RLFJ_ADD_ROBOT_DIR ${CMAKE_CURRENT_LIST_DIR})

function(rlfj_add_robot target description)
  get_filename_component(yaml "${description}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
  if(NOT EXISTS "${yaml}")
    message(FATAL_ERROR "rlfj_add_robot(${target}): ${yaml} does not exist")
  endif()
  # The robot's name names the generated namespace and folder, so it is
  # needed now; reconfigure when the description changes (it may rename).
  file(STRINGS "${yaml}" name_line REGEX "^name:[ \t]*[A-Za-z_][A-Za-z0-9_]*[ \t]*(#.*)?$" LIMIT_COUNT 1)
  string(REGEX REPLACE "^name:[ \t]*([A-Za-z_][A-Za-z0-9_]*).*$" "\\1" robot "${name_line}")
  if(NOT robot)
    message(FATAL_ERROR "rlfj_add_robot(${target}): ${yaml} has no top-level 'name:' that is a C++ identifier")
  endif()
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${yaml}")

  set(root "${CMAKE_CURRENT_BINARY_DIR}/rlfj_robots/${target}")
  set(out "${root}/generated/${robot}")
  add_custom_command(
    OUTPUT "${out}/model.hpp" "${out}/meta.json"
    BYPRODUCTS "${out}/psfb.hpp" "${out}/ofb.hpp"
    COMMAND rlfj::rlfj codegen "${yaml}" -o "${out}" --no-module
    DEPENDS "${yaml}" rlfj::rlfj
    COMMENT "rlfj codegen ${description} (robot ${robot})"
    VERBATIM)
  set(registration "${root}/register_${robot}.cc")
  configure_file("${_RLFJ_ADD_ROBOT_DIR}/rlfj_robot_registration.cc.in" "${registration}" @ONLY)
  # Large straight-line generated code: -O2 -g0, as rlfj compiles its own.
  set_source_files_properties("${registration}" PROPERTIES
    COMPILE_OPTIONS "-O2;-g0" OBJECT_DEPENDS "${out}/model.hpp")
  target_sources(${target} PRIVATE "${registration}" "${out}/model.hpp")
  target_include_directories(${target} PRIVATE "${root}")
  target_link_libraries(${target} PRIVATE rlfj::robots)
endfunction()
