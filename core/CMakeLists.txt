# rlfj_core: the bottom of the dependency graph. What every module shares and
# nothing else: input errors naming file, line and key, and the YAML field
# reader that raises them. It depends on no other rlfj library.
add_library(rlfj_core yaml_field.cc yaml_load.cc json_scan.cc number.cc utf8.cc identifier.cc)
target_include_directories(rlfj_core PUBLIC ${RLFJ_SOURCE_ROOT})
target_link_libraries(rlfj_core PUBLIC yaml-cpp)
