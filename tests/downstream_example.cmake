# ctest downstream_example (tests/CMakeLists.txt): installs this build into a
# fresh prefix, then configures, builds and runs examples/downstream against
# it (find_package(rlfj), rlfj_add_robot). Nothing of rlfj is recompiled:
# `cmake --install` only copies what the build made.
#   cmake -DRLFJ_BUILD_DIR=... -DRLFJ_SOURCE_DIR=... -DWORK_DIR=... -P downstream_example.cmake
foreach(var RLFJ_BUILD_DIR RLFJ_SOURCE_DIR WORK_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "downstream_example.cmake: -D${var}=... is required")
  endif()
endforeach()

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "$ ${ARGN}\n${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}")
  endif()
  set(last_output "${out}${err}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
run(${CMAKE_COMMAND} --install ${RLFJ_BUILD_DIR} --prefix ${prefix})
foreach(f bin/rlfj include/rlfj/robot.h include/rlfj/runtime/robot_model.h lib/cmake/rlfj/rlfjConfig.cmake
          lib/cmake/rlfj/rlfjConfigVersion.cmake share/rlfj/robots/imi2.yaml share/rlfj/generated/imi2/model.hpp)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "not installed: ${prefix}/${f}")
  endif()
endforeach()

set(launcher "")
find_program(CCACHE ccache)
if(CCACHE)
  set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${CCACHE})
endif()
run(${CMAKE_COMMAND} -S ${RLFJ_SOURCE_DIR}/examples/downstream -B ${WORK_DIR}/build -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${prefix} ${launcher})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build -j2)
run(${WORK_DIR}/build/downstream)
if(NOT last_output MATCHES "PASS")
  message(FATAL_ERROR "the downstream example did not pass")
endif()

# Regenerated when its description changes: touch it, rebuild, and the
# codegen step runs again.
file(TOUCH ${RLFJ_SOURCE_DIR}/examples/downstream/robots/downstream2.yaml)
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build -j2)
if(NOT last_output MATCHES "rlfj codegen robots/downstream2.yaml")
  message(FATAL_ERROR "changing the description did not rerun rlfj codegen")
endif()
file(REMOVE_RECURSE ${WORK_DIR})
