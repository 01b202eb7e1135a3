find_package(benchmark REQUIRED)
# The orocos-kdl config defines orocos_kdl_LIBRARIES but no imported target.
find_package(orocos_kdl REQUIRED)

# Speed is measured at full optimisation for this machine; the flags are set on
# the bench targets only, the libraries keep the project's.
# -Wno-maybe-uninitialized: GCC 12 false positive inside avx512fintrin.h (Eigen at -march=native).
set(RLFJ_BENCH_OPTIONS -O3 -march=native -Wno-maybe-uninitialized)

# model_bench compiles generated/puma560/model.hpp itself (the direct calls);
# the registry's copy in rlfj_robots keeps the project's -O2.
add_executable(model_bench model_bench.cc)
target_include_directories(model_bench PRIVATE ${RLFJ_SOURCE_ROOT})
target_compile_options(model_bench PRIVATE ${RLFJ_BENCH_OPTIONS})
target_compile_definitions(model_bench PRIVATE RLFJ_SOURCE_DIR="${RLFJ_SOURCE_ROOT}")
# kdl_parser: see tests/CMakeLists.txt (found directly, its .pc is unusable on Debian).
find_library(RLFJ_KDL_PARSER_LIBRARY kdl_parser REQUIRED)
target_link_libraries(model_bench PRIVATE
  benchmark::benchmark rlfj_codegen rlfj_runtime yaml-cpp nlohmann_json::nlohmann_json ${orocos_kdl_LIBRARIES}
  ${RLFJ_KDL_PARSER_LIBRARY} PkgConfig::URDFDOM)

add_executable(codegen_bench codegen_bench.cc)
target_include_directories(codegen_bench PRIVATE ${RLFJ_SOURCE_ROOT})
target_compile_options(codegen_bench PRIVATE ${RLFJ_BENCH_OPTIONS})
target_compile_definitions(codegen_bench PRIVATE RLFJ_SOURCE_DIR="${RLFJ_SOURCE_ROOT}")
target_link_libraries(codegen_bench PRIVATE benchmark::benchmark rlfj_codegen)

# The generated PSFB controller per call, next to the plant's right-hand side.
add_executable(controller_bench controller_bench.cc)
target_include_directories(controller_bench PRIVATE ${RLFJ_SOURCE_ROOT})
target_compile_options(controller_bench PRIVATE ${RLFJ_BENCH_OPTIONS})
target_compile_definitions(controller_bench PRIVATE RLFJ_SOURCE_DIR="${RLFJ_SOURCE_ROOT}")
target_link_libraries(controller_bench PRIVATE benchmark::benchmark rlfj_verify rlfj_sim rlfj_runtime nlohmann_json::nlohmann_json)

# Closed-loop simulation speed (runtime/simulator.h): the 60 s imi2 rigid_pd
# scenario, continuous and sampled at 2.5 kHz.
add_executable(sim_bench sim_bench.cc)
target_include_directories(sim_bench PRIVATE ${RLFJ_SOURCE_ROOT})
target_compile_options(sim_bench PRIVATE ${RLFJ_BENCH_OPTIONS})
target_compile_definitions(sim_bench PRIVATE RLFJ_SOURCE_DIR="${RLFJ_SOURCE_ROOT}")
target_link_libraries(sim_bench PRIVATE benchmark::benchmark rlfj_sim)

# Identification time on a 60 s log at 2.5 kHz (identify/): reading,
# filtering, IDIM-LS, output error.
# Without -march=native: Eigen matrices cross the library boundary here, and
# Eigen's allocation alignment (hence its free()) depends on the vector ISA
# each translation unit was compiled for; the time is spent in rlfj_identify.
add_executable(identify_bench identify_bench.cc)
target_include_directories(identify_bench PRIVATE ${RLFJ_SOURCE_ROOT})
target_compile_options(identify_bench PRIVATE -O3)
target_compile_definitions(identify_bench PRIVATE RLFJ_SOURCE_DIR="${RLFJ_SOURCE_ROOT}")
target_link_libraries(identify_bench PRIVATE benchmark::benchmark rlfj_identify)

# The exported controllers (rlfj export controller, deploy/) per step, next to
# the registry's derivative. The exports are written at build time and
# compiled as a hardware build would compile them (C++17, -O2, no
# exceptions), not with the bench flags.
set(RLFJ_BENCH_EXPORT_OBJECTS "")
set(RLFJ_BENCH_EXPORT_DIRS "")
foreach(pair imi2_psfb imi2_ofb planar3_psfb planar3_ofb)
  string(REPLACE "_" ";" parts ${pair})
  list(GET parts 0 robot)
  list(GET parts 1 controller)
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/export/${pair})
  add_custom_command(OUTPUT ${dir}/${pair}.h ${dir}/${pair}.hpp ${dir}/${pair}.cpp
    COMMAND $<TARGET_FILE:rlfj> export controller ${robot} --controller ${controller} -o ${dir}
    DEPENDS rlfj WORKING_DIRECTORY ${RLFJ_SOURCE_ROOT}
    COMMENT "rlfj export controller ${robot} --controller ${controller}")
  add_library(bench_export_${pair} OBJECT ${dir}/${pair}.cpp)
  set_target_properties(bench_export_${pair} PROPERTIES CXX_STANDARD 17 CXX_EXTENSIONS OFF)
  target_compile_options(bench_export_${pair} PRIVATE -O2 -fno-exceptions -fno-rtti -ffp-contract=off)
  list(APPEND RLFJ_BENCH_EXPORT_OBJECTS $<TARGET_OBJECTS:bench_export_${pair}>)
  list(APPEND RLFJ_BENCH_EXPORT_DIRS ${dir})
endforeach()
add_executable(export_bench export_bench.cc ${RLFJ_BENCH_EXPORT_OBJECTS})
target_include_directories(export_bench PRIVATE ${RLFJ_SOURCE_ROOT} ${RLFJ_BENCH_EXPORT_DIRS})
target_compile_options(export_bench PRIVATE ${RLFJ_BENCH_OPTIONS})
target_link_libraries(export_bench PRIVATE benchmark::benchmark rlfj_verify rlfj_runtime)

# rlfj sweep (sweep/): tasks per second at 1 and 2 threads, a task's overhead
# over a bare Simulate of the same scenario, merge time for 10^4 rows.
add_executable(sweep_bench sweep_bench.cc)
target_include_directories(sweep_bench PRIVATE ${RLFJ_SOURCE_ROOT})
target_compile_options(sweep_bench PRIVATE -O3)
target_compile_definitions(sweep_bench PRIVATE RLFJ_SOURCE_DIR="${RLFJ_SOURCE_ROOT}")
target_link_libraries(sweep_bench PRIVATE benchmark::benchmark rlfj_sweep)

# The stiff continuous scenarios (issue 15, item 5): CVODE BDF variants,
# ARKODE DIRK/ESDIRK and KLU on short pieces against a tight reference.
find_package(SUNDIALS 6 REQUIRED CONFIG)
add_executable(stiff_bench stiff_bench.cc)
target_include_directories(stiff_bench PRIVATE ${RLFJ_SOURCE_ROOT})
target_compile_options(stiff_bench PRIVATE ${RLFJ_BENCH_OPTIONS})
target_compile_definitions(stiff_bench PRIVATE RLFJ_SOURCE_DIR="${RLFJ_SOURCE_ROOT}")
target_link_libraries(stiff_bench PRIVATE benchmark::benchmark rlfj_sim rlfj_verify SUNDIALS::cvode_shared SUNDIALS::arkode_shared
                      SUNDIALS::sunlinsoldense_shared SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsolklu_shared
                      SUNDIALS::sunmatrixsparse_shared SUNDIALS::nvecserial_shared)
