add_library(rlfj_cli_codegen codegen_command.cc)
target_include_directories(rlfj_cli_codegen PUBLIC ${RLFJ_SOURCE_ROOT})
target_link_libraries(rlfj_cli_codegen PUBLIC rlfj_codegen PRIVATE fmt::fmt)

# Bootstrap: regenerates code without depending on any generated code.
add_executable(rlfj-codegen bootstrap_main.cc)
target_link_libraries(rlfj-codegen PRIVATE rlfj_cli_codegen)

add_library(rlfj_cli eval_command.cc tune_command.cc verify_command.cc)
target_include_directories(rlfj_cli PUBLIC ${RLFJ_SOURCE_ROOT})
target_link_libraries(rlfj_cli PUBLIC rlfj_verify rlfj_runtime rlfj_codegen nlohmann_json::nlohmann_json PRIVATE fmt::fmt yaml-cpp)

# Loadable robot modules from the CLI (codegen builds them, lookups announce them).
add_library(rlfj_cli_modules robot_modules.cc)
target_include_directories(rlfj_cli_modules PUBLIC ${RLFJ_SOURCE_ROOT})
target_link_libraries(rlfj_cli_modules PUBLIC rlfj_robots PRIVATE fmt::fmt nlohmann_json::nlohmann_json)

add_executable(rlfj main.cc)
target_link_libraries(rlfj PRIVATE rlfj_cli_codegen rlfj_cli rlfj_cli_modules fmt::fmt)

# `rlfj simulate` and `rlfj report` (runtime/run_folder.h).
add_library(rlfj_cli_simulate simulate_command.cc)
target_include_directories(rlfj_cli_simulate PUBLIC ${RLFJ_SOURCE_ROOT})
target_link_libraries(rlfj_cli_simulate PUBLIC rlfj_sim PRIVATE fmt::fmt nlohmann_json::nlohmann_json)
target_link_libraries(rlfj PRIVATE rlfj_cli_simulate)
# `rlfj identify` (identify/).
add_library(rlfj_cli_identify identify_command.cc)
target_include_directories(rlfj_cli_identify PUBLIC ${RLFJ_SOURCE_ROOT})
target_link_libraries(rlfj_cli_identify PUBLIC rlfj_identify PRIVATE fmt::fmt)
target_link_libraries(rlfj PRIVATE rlfj_cli_identify)
# `rlfj export controller` (deploy/).
add_library(rlfj_cli_export export_command.cc)
target_include_directories(rlfj_cli_export PUBLIC ${RLFJ_SOURCE_ROOT})
target_link_libraries(rlfj_cli_export PUBLIC rlfj_deploy rlfj_sim PRIVATE fmt::fmt yaml-cpp)
target_link_libraries(rlfj PRIVATE rlfj_cli_export)
# `rlfj sweep` (sweep/).
add_library(rlfj_cli_sweep sweep_command.cc)
target_include_directories(rlfj_cli_sweep PUBLIC ${RLFJ_SOURCE_ROOT})
target_link_libraries(rlfj_cli_sweep PUBLIC rlfj_sweep PRIVATE fmt::fmt)
target_link_libraries(rlfj PRIVATE rlfj_cli_sweep)

# The CLI only parses and prints; the work is in the libraries. Its units
# instantiate CLI11's header-only code, which at -O3 is most of their compile
# CPU (verify_command.cc: 24.1 s at -O3, 14.1 s at -O1).
foreach(t rlfj_cli_codegen rlfj-codegen rlfj_cli rlfj_cli_modules rlfj rlfj_cli_simulate rlfj_cli_identify
          rlfj_cli_export rlfj_cli_sweep)
  target_compile_options(${t} PRIVATE -O1)
endforeach()
