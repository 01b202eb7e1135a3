# `rlfj sweep` (docs/sweep.md): a study of many scenario variants as tasks,
# run by a thread pool, MPI ranks or Slurm array shards, merged into one table.
find_package(Threads REQUIRED)
add_library(rlfj_sweep
  gain_search.cc
  gain_search_spec.cc
  key_path.cc
  latin_hypercube.cc
  mpi_world.cc
  sbatch.cc
  shard_file.cc
  sweep_merge.cc
  sweep_run.cc
  sweep_spec.cc
  sweep_summary.cc
  sweep_task.cc)
target_include_directories(rlfj_sweep PUBLIC ${RLFJ_SOURCE_ROOT})
target_link_libraries(rlfj_sweep
  PUBLIC rlfj_sim rlfj_core yaml-cpp
  PRIVATE fmt::fmt nlohmann_json::nlohmann_json Threads::Threads)
# MPI is optional: without libopenmpi-dev, `mpirun rlfj sweep` is refused
# with a message and the thread pool and --shard still work.
set(MPI_CXX_SKIP_MPICXX ON)  # the C API only (no deprecated C++ bindings)
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  target_link_libraries(rlfj_sweep PRIVATE MPI::MPI_CXX)
  target_compile_definitions(rlfj_sweep PRIVATE RLFJ_HAVE_MPI=1)
  set(RLFJ_HAVE_MPI ON PARENT_SCOPE)
  message(STATUS "rlfj sweep: MPI found (${MPI_CXX_LIBRARIES})")
else()
  set(RLFJ_HAVE_MPI OFF PARENT_SCOPE)
  message(STATUS "rlfj sweep: MPI not found; mpirun rlfj sweep will be refused")
endif()
