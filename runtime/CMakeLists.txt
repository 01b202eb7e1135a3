# Every generated/<robot>/model.hpp becomes a set of translation units that
# register the robot; a new robot is picked up on the next build
# (CONFIGURE_DEPENDS). One unit instantiates the model functions for double,
# one for std::complex<double>, and one unit per (controller, scalar, function)
# a controller's function; robot_<robot>.cc assembles the RobotModel from
# them. The instantiations are the expensive part: split this way they compile
# in parallel and each stays within the per-unit budget of docs/performance.md
# (a 7-DOF arm's model and controllers in one unit took minutes).
file(GLOB RLFJ_GENERATED_MODELS CONFIGURE_DEPENDS ${RLFJ_SOURCE_ROOT}/generated/*/model.hpp)
file(GLOB RLFJ_GENERATED_CONTROLLERS CONFIGURE_DEPENDS ${RLFJ_SOURCE_ROOT}/generated/*/psfb.hpp
     ${RLFJ_SOURCE_ROOT}/generated/*/ofb.hpp)
set(RLFJ_ROBOT_NAMES "")
set(RLFJ_ROBOT_SOURCES "")
set(RLFJ_ROBOT_O1_SOURCES "")
set(RLFJ_ROBOT_LARGE_OFFLINE_SOURCES "")
# Optimisation levels of the generated units (applied below): the real-time
# path (double model and derivative) at -O2; what serves complex-step
# derivatives, verification and logging at less. The 6- and 7-DOF arms'
# headers are the ones over this size.
set(RLFJ_LARGE_HEADER_BYTES 131072)
function(rlfj_complex_unit src header_bytes)
  if(header_bytes GREATER RLFJ_LARGE_HEADER_BYTES)
    set(RLFJ_ROBOT_LARGE_OFFLINE_SOURCES ${RLFJ_ROBOT_LARGE_OFFLINE_SOURCES} ${src} PARENT_SCOPE)
  else()
    set(RLFJ_ROBOT_O1_SOURCES ${RLFJ_ROBOT_O1_SOURCES} ${src} PARENT_SCOPE)
  endif()
endfunction()
set(RLFJ_REGISTRY_DIR ${CMAKE_CURRENT_BINARY_DIR}/registry)
set(RLFJ_SCALAR_d "double")
set(RLFJ_SCALAR_c "std::complex<double>")
foreach(header ${RLFJ_GENERATED_MODELS})
  get_filename_component(dir ${header} DIRECTORY)
  get_filename_component(robot ${dir} NAME)
  list(APPEND RLFJ_ROBOT_NAMES ${robot})
  set(includes "#include \"generated/${robot}/model.hpp\"\n")
  set(decls "")
  set(assign "  m.f = ${robot}_model_d();\n  m.c = ${robot}_model_c();\n")
  file(SIZE ${header} model_bytes)
  foreach(s d c)
    set(src ${RLFJ_REGISTRY_DIR}/robot_${robot}_model_${s}.cc)
    file(CONFIGURE OUTPUT ${src} CONTENT
"#include \"generated/${robot}/model.hpp\"
#include \"runtime/robot_model.h\"
namespace rlfj::registry {
ModelFunctions<${RLFJ_SCALAR_${s}}> ${robot}_model_${s}() {
  namespace g = ::rlfj::generated::${robot};
  return RLFJ_MODEL_FUNCTIONS(g, ${RLFJ_SCALAR_${s}});
}
}  // namespace rlfj::registry
")
    list(APPEND RLFJ_ROBOT_SOURCES ${src})
    if(s STREQUAL "c")
      rlfj_complex_unit(${src} ${model_bytes})
    endif()
    string(APPEND decls "ModelFunctions<${RLFJ_SCALAR_${s}}> ${robot}_model_${s}();\n")
  endforeach()
  foreach(kind psfb ofb)
    if(NOT EXISTS ${dir}/${kind}.hpp)
      continue()
    endif()
    file(SIZE ${dir}/${kind}.hpp controller_bytes)
    string(APPEND includes "#include \"generated/${robot}/${kind}.hpp\"\n")
    string(APPEND assign "  m.${kind} = RLFJ_CONTROLLER_INFO_DATA(${robot}, ${kind});\n")
    foreach(s d c)
      foreach(f derivative intermediates initial_state)
        set(fn ${robot}_${kind}_${s}_${f})
        set(src ${RLFJ_REGISTRY_DIR}/robot_${fn}.cc)
        set(type "decltype(&::rlfj::generated::${robot}::${kind}::${f}<${RLFJ_SCALAR_${s}}>)")
        file(CONFIGURE OUTPUT ${src} CONTENT
"#include \"generated/${robot}/${kind}.hpp\"
namespace rlfj::registry {
${type} ${fn}() { return &::rlfj::generated::${robot}::${kind}::${f}<${RLFJ_SCALAR_${s}}>; }
}  // namespace rlfj::registry
")
        list(APPEND RLFJ_ROBOT_SOURCES ${src})
        if(s STREQUAL "c")
          rlfj_complex_unit(${src} ${controller_bytes})
        elseif(f STREQUAL "intermediates" AND controller_bytes GREATER RLFJ_LARGE_HEADER_BYTES)
          list(APPEND RLFJ_ROBOT_LARGE_OFFLINE_SOURCES ${src})
        endif()
        string(APPEND decls "${type} ${fn}();\n")
        if(s STREQUAL "d")
          string(APPEND assign "  m.${kind}.f.${f} = ${fn}();\n")
        else()
          string(APPEND assign "  m.${kind}.c.${f} = ${fn}();\n")
        endif()
      endforeach()
    endforeach()
  endforeach()
  set(src ${RLFJ_REGISTRY_DIR}/robot_${robot}.cc)
  file(CONFIGURE OUTPUT ${src} CONTENT
"${includes}#include \"runtime/robot_model.h\"
namespace rlfj::registry {
${decls}RobotModel Make_${robot}() {
  RobotModel m = RLFJ_ROBOT_MODEL_DATA(${robot});
${assign}  return m;
}
}  // namespace rlfj::registry
")
  list(APPEND RLFJ_ROBOT_SOURCES ${src})
endforeach()
set(list_decls "")
set(calls "")
foreach(robot ${RLFJ_ROBOT_NAMES})
  string(APPEND list_decls "RobotModel Make_${robot}();\n")
  string(APPEND calls "  v.push_back(Make_${robot}());\n")
endforeach()
file(CONFIGURE OUTPUT ${RLFJ_REGISTRY_DIR}/runtime/robot_registry_list.h CONTENT
"#pragma once
#include <vector>
#include \"runtime/robot_model.h\"
namespace rlfj::registry {
${list_decls}inline std::vector<RobotModel> MakeAllRobots() {
  std::vector<RobotModel> v;
${calls}  return v;
}
}  // namespace rlfj::registry
")
# Large generated headers: -O2 compiles several times faster than -O3 at the
# same speed (docs/design.md); -g0 because debug information for straight-line
# code of thousands of temporaries costs minutes (variable tracking) and
# shows nothing useful.
set_source_files_properties(${RLFJ_ROBOT_SOURCES} PROPERTIES COMPILE_OPTIONS "-O2;-g0")
# The std::complex<double> instantiations serve complex-step derivatives
# (Jacobians, verification), not the real-time path: -O1 compiles a 7-DOF
# controller function in half the time of -O2, and without -ffast-math the
# results are the same IEEE operations at every level. For the arms' large
# headers -O0 (7-9x less compile CPU than -O1, docs/arms.md), and so their
# double intermediates (logging, verification) too.
set_source_files_properties(${RLFJ_ROBOT_O1_SOURCES} PROPERTIES COMPILE_OPTIONS "-O1;-g0")
# -O0 makes the arms' complex-step work ~2.7x slower (docs/arms.md); who
# runs many `rlfj tune` passes on an arm can trade build time back for them.
set(RLFJ_LARGE_COMPLEX_OPTIONS "-O0;-g0" CACHE STRING
    "Compile options of the complex-step and intermediates units of generated headers over 128 KiB (e.g. -O1;-g0)")
set_source_files_properties(${RLFJ_ROBOT_LARGE_OFFLINE_SOURCES} PROPERTIES COMPILE_OPTIONS "${RLFJ_LARGE_COMPLEX_OPTIONS}")
if(RLFJ_SANITIZE)
  # Instrumenting puma560's 8000 lines of straight-line arithmetic takes GCC
  # over half an hour; the generated code only reads and writes the caller's
  # arrays at fixed indices, whose sizes the tests check.
  set_property(SOURCE ${RLFJ_ROBOT_SOURCES} APPEND PROPERTY COMPILE_OPTIONS "-fno-sanitize=address,undefined")
endif()

# Loadable robot modules (runtime/robot_module.h): compiled with the compiler
# rlfj is configured with, recorded here; no generated code in this library.
file(CONFIGURE OUTPUT ${RLFJ_REGISTRY_DIR}/runtime/module_toolchain.h CONTENT
"#pragma once
// Written by CMake (runtime/CMakeLists.txt): how rlfj compiles robot modules.
namespace rlfj::module_toolchain {
inline constexpr const char* kCompiler = \"${CMAKE_CXX_COMPILER}\";
inline constexpr const char* kSourceIncludeDir = \"${RLFJ_SOURCE_ROOT}\";
}  // namespace rlfj::module_toolchain
")
add_library(rlfj_robot_modules robot_module.cc run_process.cc)
target_include_directories(rlfj_robot_modules PUBLIC $<BUILD_INTERFACE:${RLFJ_SOURCE_ROOT}>
                           PRIVATE $<BUILD_INTERFACE:${RLFJ_REGISTRY_DIR}>)
target_link_libraries(rlfj_robot_modules PUBLIC ${CMAKE_DL_LIBS} PRIVATE rlfj_core nlohmann_json::nlohmann_json)

add_library(rlfj_robots robot_registry.cc ${RLFJ_ROBOT_SOURCES})
target_include_directories(rlfj_robots PUBLIC $<BUILD_INTERFACE:${RLFJ_SOURCE_ROOT}>
                           PRIVATE $<BUILD_INTERFACE:${RLFJ_REGISTRY_DIR}>)
target_link_libraries(rlfj_robots PUBLIC rlfj_robot_modules)
set_property(GLOBAL PROPERTY RLFJ_ROBOT_NAMES "${RLFJ_ROBOT_NAMES}")

# The generated controllers as rlfj::Controller, their gains, and `rlfj eval`'s
# evaluation at a point.
add_library(rlfj_runtime evaluate_point.cc generated_controller.cc psfb_gains.cc)
target_include_directories(rlfj_runtime PUBLIC ${RLFJ_SOURCE_ROOT})
target_link_libraries(rlfj_runtime PUBLIC rlfj_core rlfj_robots Eigen3::Eigen nlohmann_json::nlohmann_json)

# Simulation runtime (issue 4): plant of eq. (1), desired trajectories, the
# CVODE closed loop (continuous and sampled-data), baseline controllers, the
# controller registry, scenarios and run folders.
find_package(SUNDIALS 6 REQUIRED CONFIG)
# LAPACK's dgetrf/dgetrs for CVODE's dense linear systems (lapack_dense_solver.h).
pkg_check_modules(RLFJ_SIM_LAPACKE REQUIRED IMPORTED_TARGET lapacke)
add_library(rlfj_sim
  accuracy.cc
  accuracy_options.cc
  controller_registry.cc
  csv_log.cc
  explicit_runge_kutta.cc
  feedforward.cc
  lapack_dense_solver.cc
  plant.cc
  gnuplot_quote.cc
  plots.cc
  rigid_pd.cc
  run_summary.cc
  run_comparison.cc
  run_folder.cc
  scenario.cc
  scenario_gains.cc
  simulator.cc
  time_expression.cc
  trajectory.cc)
target_include_directories(rlfj_sim PUBLIC ${RLFJ_SOURCE_ROOT})
target_compile_definitions(rlfj_sim PRIVATE RLFJ_VERSION="${PROJECT_VERSION}")
target_link_libraries(rlfj_sim
  PUBLIC rlfj_runtime rlfj_core yaml-cpp
  PRIVATE fmt::fmt nlohmann_json::nlohmann_json
          SUNDIALS::cvode_shared SUNDIALS::sunlinsoldense_shared SUNDIALS::sunmatrixdense_shared
          SUNDIALS::nvecserial_shared SUNDIALS::sunnonlinsolfixedpoint_shared PkgConfig::RLFJ_SIM_LAPACKE)
