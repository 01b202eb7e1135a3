find_package(GTest REQUIRED)
include(GoogleTest)

# rlfj_add_test(NAME SOURCES ... LIBS ...): one GoogleTest executable per unit.
# Tests run from the source root so that robots/, scenarios/ and generated/
# resolve as in the README.
function(rlfj_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main ${T_LIBS})
  target_include_directories(${name} PRIVATE ${RLFJ_SOURCE_ROOT})
  # The code under test is in the libraries, built as configured; the tests'
  # own units at -O1 take 80 % of their -O3 compile CPU (567 s against 708 s
  # for all 53; docs/development.md), and the build is most of CI's time.
  target_compile_options(${name} PRIVATE -O1)
  target_compile_definitions(${name} PRIVATE
    RLFJ_SOURCE_DIR="${RLFJ_SOURCE_ROOT}"
    RLFJ_CODEGEN_EXE="$<TARGET_FILE:rlfj-codegen>"
    RLFJ_EXE="$<TARGET_FILE:rlfj>")
  add_dependencies(${name} rlfj-codegen rlfj)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${RLFJ_SOURCE_ROOT} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)
endfunction()

rlfj_add_test(model_checks_test SOURCES model_checks_test.cc LIBS rlfj_verify rlfj_runtime)
rlfj_add_test(codegen_determinism_test SOURCES codegen_determinism_test.cc LIBS rlfj_codegen)
rlfj_add_test(zero_test_test SOURCES zero_test_test.cc LIBS rlfj_codegen)
find_package(Ceres REQUIRED)
rlfj_add_test(emitter_test SOURCES emitter_test.cc LIBS rlfj_codegen rlfj_runtime Ceres::ceres)
rlfj_add_test(emitter_text_test SOURCES emitter_text_test.cc LIBS rlfj_codegen)
rlfj_add_test(psfb_test SOURCES psfb_test.cc LIBS rlfj_codegen rlfj_runtime rlfj_verify)
rlfj_add_test(ofb_test SOURCES ofb_test.cc LIBS rlfj_codegen rlfj_runtime rlfj_sim rlfj_verify)
rlfj_add_test(eval_command_test SOURCES eval_command_test.cc LIBS rlfj_runtime)
rlfj_add_test(gain_analysis_test SOURCES gain_analysis_test.cc LIBS rlfj_cli rlfj_verify rlfj_runtime)
rlfj_add_test(eigenvalues_test SOURCES eigenvalues_test.cc LIBS rlfj_verify)

# Reference dynamics from orocos-kdl (the config defines orocos_kdl_LIBRARIES
# but no imported target).
find_package(orocos_kdl REQUIRED)
rlfj_add_test(kdl_reference_test SOURCES kdl_reference_test.cc
  LIBS rlfj_codegen rlfj_runtime yaml-cpp ${orocos_kdl_LIBRARIES})
rlfj_add_test(description_test SOURCES description_test.cc LIBS rlfj_codegen)

# Simulation runtime (issue 4).
rlfj_add_test(trajectory_test SOURCES trajectory_test.cc LIBS rlfj_sim)
rlfj_add_test(time_expression_test SOURCES time_expression_test.cc LIBS rlfj_sim)
rlfj_add_test(plant_test SOURCES plant_test.cc LIBS rlfj_sim)
rlfj_add_test(dynamics_test SOURCES dynamics_test.cc LIBS rlfj_runtime)
rlfj_add_test(simulator_test SOURCES simulator_test.cc LIBS rlfj_sim)
# SUNLinSol_Dense: the reference the LAPACK solver is compared with.
find_package(SUNDIALS 6 REQUIRED CONFIG)
rlfj_add_test(lapack_dense_solver_test SOURCES lapack_dense_solver_test.cc LIBS rlfj_sim SUNDIALS::sunlinsoldense_shared
              SUNDIALS::sunmatrixdense_shared SUNDIALS::nvecserial_shared)
rlfj_add_test(scenario_test SOURCES scenario_test.cc LIBS rlfj_sim)
rlfj_add_test(stiff_variant_test SOURCES stiff_variant_test.cc LIBS rlfj_sim)
rlfj_add_test(run_folder_test SOURCES run_folder_test.cc LIBS rlfj_sim nlohmann_json::nlohmann_json)
rlfj_add_test(csv_round_trip_test SOURCES csv_round_trip_test.cc LIBS rlfj_sim)
rlfj_add_test(accuracy_test SOURCES accuracy_test.cc LIBS rlfj_sim nlohmann_json::nlohmann_json)

# Identification (issue 5).
rlfj_add_test(csv_table_test SOURCES csv_table_test.cc LIBS rlfj_core)
rlfj_add_test(log_reader_test SOURCES log_reader_test.cc LIBS rlfj_identify)
rlfj_add_test(estimate_summary_test SOURCES estimate_summary_test.cc LIBS rlfj_identify Ceres::ceres)
rlfj_add_test(signal_processing_test SOURCES signal_processing_test.cc LIBS rlfj_identify)
rlfj_add_test(identification_test SOURCES identification_test.cc LIBS rlfj_identify)
rlfj_add_test(idim_ls_test SOURCES idim_ls_test.cc LIBS rlfj_identify)
rlfj_add_test(identification_arms_test SOURCES identification_arms_test.cc LIBS rlfj_identify)
rlfj_add_test(output_error_test SOURCES output_error_test.cc LIBS rlfj_identify)
rlfj_add_test(adaptive_estimates_test SOURCES adaptive_estimates_test.cc LIBS rlfj_identify)
rlfj_add_test(reference_values_test SOURCES reference_values_test.cc LIBS rlfj_identify)
rlfj_add_test(report_test SOURCES report_test.cc LIBS rlfj_identify)
rlfj_add_test(identify_command_test SOURCES identify_command_test.cc LIBS rlfj_identify)

# Reliability of outputs (issue 10): the output folder, the divergence guard,
# and fault injection (kill -9, write failures, concurrent writers).
rlfj_add_test(output_folder_test SOURCES output_folder_test.cc LIBS rlfj_core)
rlfj_add_test(stop_when_test SOURCES stop_when_test.cc LIBS rlfj_sim)
rlfj_add_test(output_faults_test SOURCES output_faults_test.cc LIBS rlfj_sim rlfj_codegen nlohmann_json::nlohmann_json)

# Issue 10, inputs: shared input checks, gnuplot quoting, the bad-input corpus
# through the real binary, and the mutation fuzz of every parser.
rlfj_add_test(input_hardening_test SOURCES input_hardening_test.cc LIBS rlfj_cli rlfj_sim rlfj_codegen rlfj_core)
rlfj_add_test(bad_inputs_test SOURCES bad_inputs_test.cc LIBS)
rlfj_add_test(parser_fuzz_test SOURCES parser_fuzz_test.cc LIBS rlfj_cli rlfj_sim rlfj_identify rlfj_codegen)

# rlfj export controller (deploy/, docs/deployment.md). Each case is exported
# at build time by the rlfj binary from the source root (so the export's text
# does not depend on the build folder), compiled as C++17 on its own and
# driven against the simulator's sampled controller over the scenario's run.
enable_language(C)
rlfj_add_test(export_test SOURCES export_test.cc LIBS rlfj_deploy)
set(RLFJ_EXPORT_CASES
  "ofb_imi2|imi2|ofb|complete"
  "psfb_imi2_30khz|imi2|psfb|complete"
  "paper_imi2|imi2|psfb|"
  "paper_imi2_tuned_emk|imi2|emk|")
foreach(case ${RLFJ_EXPORT_CASES})
  string(REPLACE "|" ";" fields "${case}")
  list(GET fields 0 scenario)
  list(GET fields 1 robot)
  list(GET fields 2 controller)
  list(LENGTH fields count)
  set(complete "")
  if(count GREATER 3)
    list(GET fields 3 complete)
  endif()
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/export/${scenario})
  set(base ${robot}_${controller})
  add_custom_command(OUTPUT ${dir}/${base}.h ${dir}/${base}.hpp ${dir}/${base}.cpp
    COMMAND $<TARGET_FILE:rlfj> export controller ${robot} --controller ${controller}
            --scenario scenarios/${scenario}.yaml -o ${dir}
    DEPENDS rlfj ${RLFJ_SOURCE_ROOT}/scenarios/${scenario}.yaml
    WORKING_DIRECTORY ${RLFJ_SOURCE_ROOT}
    COMMENT "rlfj export controller ${robot} --controller ${controller} --scenario scenarios/${scenario}.yaml")
  # The export as a hardware build would compile it: C++17, no exceptions, no
  # RTTI, no include path; no FMA contraction, as in the simulator.
  add_library(export_${scenario} OBJECT ${dir}/${base}.cpp)
  set_target_properties(export_${scenario} PROPERTIES CXX_STANDARD 17 CXX_EXTENSIONS OFF)
  target_compile_options(export_${scenario} PRIVATE -pedantic -fno-exceptions -fno-rtti -ffp-contract=off)
  rlfj_add_test(export_equivalence_${scenario} SOURCES export_equivalence_test.cc
                $<TARGET_OBJECTS:export_${scenario}> LIBS rlfj_sim)
  target_include_directories(export_equivalence_${scenario} PRIVATE ${dir})
  target_compile_definitions(export_equivalence_${scenario} PRIVATE
    RLFJ_EXPORT_HPP="${base}.hpp" RLFJ_EXPORT_NS=rlfj::exported::${robot}::${controller}
    RLFJ_EXPORT_SCENARIO="scenarios/${scenario}.yaml" RLFJ_EXPORT_CASE=${scenario})
  if(complete)
    target_compile_definitions(export_equivalence_${scenario} PRIVATE RLFJ_EXPORT_EXPECT_COMPLETE)
  endif()
endforeach()
# The exported trajectory generator, from a Fourier scenario (continuous mode:
# only its trajectory and gains are used here).
set(dir ${CMAKE_CURRENT_BINARY_DIR}/export/adaptive_fourier_imi2)
add_custom_command(OUTPUT ${dir}/imi2_psfb.h ${dir}/imi2_psfb.hpp ${dir}/imi2_psfb.cpp
  COMMAND $<TARGET_FILE:rlfj> export controller imi2 --scenario scenarios/adaptive_fourier_imi2.yaml -o ${dir}
  DEPENDS rlfj ${RLFJ_SOURCE_ROOT}/scenarios/adaptive_fourier_imi2.yaml
  WORKING_DIRECTORY ${RLFJ_SOURCE_ROOT}
  COMMENT "rlfj export controller imi2 --scenario scenarios/adaptive_fourier_imi2.yaml")
add_library(export_adaptive_fourier_imi2 OBJECT ${dir}/imi2_psfb.cpp)
set_target_properties(export_adaptive_fourier_imi2 PROPERTIES CXX_STANDARD 17 CXX_EXTENSIONS OFF)
target_compile_options(export_adaptive_fourier_imi2 PRIVATE -pedantic -fno-exceptions -fno-rtti -ffp-contract=off)
rlfj_add_test(export_trajectory_test SOURCES export_trajectory_test.cc
              $<TARGET_OBJECTS:export_adaptive_fourier_imi2> LIBS rlfj_sim)
target_include_directories(export_trajectory_test PRIVATE ${dir})
# The OFB export compiled by hand with the brief's flags, in C too, and linked
# by the C compiler against libm alone.
add_test(NAME export_compile_check
  COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_BINARY_DIR}/export/ofb_imi2 -DBASE=imi2_ofb
          -DCXX=${CMAKE_CXX_COMPILER} -DCC=${CMAKE_C_COMPILER} -DNM=${CMAKE_NM}
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/export_compile_check -DLOOP=${CMAKE_CURRENT_SOURCE_DIR}/export_c_loop.c.in
          -P ${CMAKE_CURRENT_SOURCE_DIR}/export_compile_check.cmake)

# Loadable robot modules and the installed package (issue 11).
rlfj_add_test(robot_module_test SOURCES robot_module_test.cc LIBS rlfj_robots nlohmann_json::nlohmann_json)
target_compile_definitions(robot_module_test PRIVATE RLFJ_TEST_MODULE_CACHE="${CMAKE_CURRENT_BINARY_DIR}/module_cache")
# A sanitized rlfj's static libraries would need the sanitizers in the
# example's link too; the example is about the package, not the sanitizers.
if(NOT RLFJ_SANITIZE)
  # With the Python module: also imports it from the installed prefix alone.
  set(rlfj_python_check "")
  if(TARGET rlfj_python)
    get_property(rlfj_python GLOBAL PROPERTY RLFJ_PYTHON_EXECUTABLE)
    set(rlfj_python_check -DPYTHON=${rlfj_python} -DPYTHON_INSTALL_DIR=${RLFJ_PYTHON_INSTALL_DIR})
  endif()
  add_test(NAME downstream_example
    COMMAND ${CMAKE_COMMAND} -DRLFJ_BUILD_DIR=${CMAKE_BINARY_DIR} -DRLFJ_SOURCE_DIR=${RLFJ_SOURCE_ROOT}
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/downstream_example ${rlfj_python_check}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/downstream_example.cmake)
  set_tests_properties(downstream_example PROPERTIES TIMEOUT 900)
endif()
# Generated-code speed (issue 14): the kinematic seam and the choice among formulations.
rlfj_add_test(kinematic_chain_test SOURCES kinematic_chain_test.cc LIBS rlfj_codegen Eigen3::Eigen)
rlfj_add_test(formulation_test SOURCES formulation_test.cc LIBS rlfj_codegen nlohmann_json::nlohmann_json)

# URDF input (codegen/urdf_chain.h) against orocos-kdl built by kdl_parser from
# the same URDF files.
# Debian's kdl_parser.pc requires a pluginlib.pc that Debian does not ship,
# so the library is found directly (headers are in /usr/include).
find_library(RLFJ_KDL_PARSER_LIBRARY kdl_parser REQUIRED)
rlfj_add_test(urdf_kdl_test SOURCES urdf_kdl_test.cc
  LIBS rlfj_codegen rlfj_runtime ${RLFJ_KDL_PARSER_LIBRARY} PkgConfig::URDFDOM ${orocos_kdl_LIBRARIES})
rlfj_add_test(urdf_chain_test SOURCES urdf_chain_test.cc LIBS rlfj_codegen)

# `rlfj sweep` (sweep/): spec checks, tasks, and the engines (threads, shards, MPI, resume).
rlfj_add_test(sweep_test SOURCES sweep_test.cc LIBS rlfj_sweep)
if(RLFJ_HAVE_MPI)
  target_compile_definitions(sweep_test PRIVATE RLFJ_HAVE_MPI=1)
endif()
# The gain search on the sweep engine (sweep/gain_search.h): sampling, ranking, spec checks, determinism.
rlfj_add_test(gain_search_test SOURCES gain_search_test.cc LIBS rlfj_sweep)
if(RLFJ_HAVE_MPI)
  target_compile_definitions(gain_search_test PRIVATE RLFJ_HAVE_MPI=1)
endif()
