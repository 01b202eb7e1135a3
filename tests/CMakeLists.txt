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
  target_compile_definitions(${name} PRIVATE
    RLFJ_SOURCE_DIR="${RLFJ_SOURCE_ROOT}"
    RLFJ_CODEGEN_EXE="$<TARGET_FILE:rlfj-codegen>"
    RLFJ_EXE="$<TARGET_FILE:rlfj>")
  add_dependencies(${name} rlfj-codegen rlfj)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${RLFJ_SOURCE_ROOT} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)
endfunction()

rlfj_add_test(model_checks_test SOURCES model_checks_test.cc LIBS rlfj_verify rlfj_runtime)
rlfj_add_test(codegen_determinism_test SOURCES codegen_determinism_test.cc LIBS rlfj_codegen)
find_package(Ceres REQUIRED)
rlfj_add_test(emitter_test SOURCES emitter_test.cc LIBS rlfj_codegen rlfj_runtime Ceres::ceres)
rlfj_add_test(psfb_test SOURCES psfb_test.cc LIBS rlfj_codegen rlfj_runtime rlfj_verify)
rlfj_add_test(ofb_test SOURCES ofb_test.cc LIBS rlfj_codegen rlfj_runtime rlfj_sim rlfj_verify)
rlfj_add_test(eval_command_test SOURCES eval_command_test.cc LIBS rlfj_cli)
rlfj_add_test(gain_analysis_test SOURCES gain_analysis_test.cc LIBS rlfj_cli rlfj_verify rlfj_runtime)

# Reference dynamics from orocos-kdl (the config defines orocos_kdl_LIBRARIES
# but no imported target).
find_package(orocos_kdl REQUIRED)
rlfj_add_test(kdl_reference_test SOURCES kdl_reference_test.cc
  LIBS rlfj_codegen rlfj_runtime yaml-cpp ${orocos_kdl_LIBRARIES})
rlfj_add_test(description_test SOURCES description_test.cc LIBS rlfj_codegen)

# Simulation runtime (issue 4).
rlfj_add_test(trajectory_test SOURCES trajectory_test.cc LIBS rlfj_sim)
rlfj_add_test(plant_test SOURCES plant_test.cc LIBS rlfj_sim)
rlfj_add_test(simulator_test SOURCES simulator_test.cc LIBS rlfj_sim)
rlfj_add_test(scenario_test SOURCES scenario_test.cc LIBS rlfj_sim)
rlfj_add_test(run_folder_test SOURCES run_folder_test.cc LIBS rlfj_sim nlohmann_json::nlohmann_json)

# Identification (issue 5).
rlfj_add_test(log_reader_test SOURCES log_reader_test.cc LIBS rlfj_identify)
rlfj_add_test(signal_processing_test SOURCES signal_processing_test.cc LIBS rlfj_identify)
rlfj_add_test(identification_test SOURCES identification_test.cc LIBS rlfj_identify)
rlfj_add_test(idim_ls_test SOURCES idim_ls_test.cc LIBS rlfj_identify)
rlfj_add_test(output_error_test SOURCES output_error_test.cc LIBS rlfj_identify)
rlfj_add_test(adaptive_estimates_test SOURCES adaptive_estimates_test.cc LIBS rlfj_identify)
rlfj_add_test(reference_values_test SOURCES reference_values_test.cc LIBS rlfj_identify)
rlfj_add_test(report_test SOURCES report_test.cc LIBS rlfj_identify)
rlfj_add_test(identify_command_test SOURCES identify_command_test.cc LIBS rlfj_identify)

# Generated-code speed (issue 14): the kinematic seam and the choice among formulations.
rlfj_add_test(kinematic_chain_test SOURCES kinematic_chain_test.cc LIBS rlfj_codegen Eigen3::Eigen)
rlfj_add_test(formulation_test SOURCES formulation_test.cc LIBS rlfj_codegen nlohmann_json::nlohmann_json)
