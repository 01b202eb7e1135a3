#include "sweep/mpi_world.h"

#include <cstdlib>
#include <stdexcept>

#ifdef RLFJ_HAVE_MPI
// The C API only: the deprecated C++ bindings do not compile cleanly with -Wextra.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace rlfj {
namespace {

bool StartedByMpirun() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE"})
    if (const char* s = std::getenv(v); s && *s) return true;
  return false;
}

// More than one process in the job, as far as the launcher's variables say
// (PMIX_RANK alone is also set by srun for a single task).
[[maybe_unused]] bool SeveralRanks() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* s = std::getenv(v); s && std::atol(s) > 1) return true;
  return false;
}

}  // namespace

bool MpiWorld::Available() {
#ifdef RLFJ_HAVE_MPI
  return true;
#else
  return false;
#endif
}

MpiWorld::MpiWorld() {
  if (!StartedByMpirun()) return;
#ifdef RLFJ_HAVE_MPI
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) MPI_Init(nullptr, nullptr);
  owns_ = !initialised;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  active_ = true;
#else
  if (!SeveralRanks()) return;  // one process: run as without mpirun
  throw std::runtime_error(
      "started by mpirun, but this rlfj was built without MPI (install libopenmpi-dev and "
      "reconfigure)");
#endif
}

MpiWorld::~MpiWorld() {
#ifdef RLFJ_HAVE_MPI
  if (owns_) MPI_Finalize();
#endif
}

void MpiWorld::Barrier() {
#ifdef RLFJ_HAVE_MPI
  if (active_) MPI_Barrier(MPI_COMM_WORLD);
#endif
}

bool MpiWorld::AllTrue(bool ok) {
#ifdef RLFJ_HAVE_MPI
  if (active_) {
    int in = ok ? 1 : 0, out = 0;
    MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_LAND, MPI_COMM_WORLD);
    return out != 0;
  }
#endif
  return ok;
}

long MpiWorld::Sum(long value) {
#ifdef RLFJ_HAVE_MPI
  if (active_) {
    long out = 0;
    MPI_Allreduce(&value, &out, 1, MPI_LONG, MPI_SUM, MPI_COMM_WORLD);
    return out;
  }
#endif
  return value;
}

void MpiWorld::Abort(int code) {
#ifdef RLFJ_HAVE_MPI
  if (active_) MPI_Abort(MPI_COMM_WORLD, code);
#endif
  std::exit(code);
}

}  // namespace rlfj
