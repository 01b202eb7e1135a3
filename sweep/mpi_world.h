#ifndef RLFJ_SWEEP_MPI_WORLD_H_
#define RLFJ_SWEEP_MPI_WORLD_H_

namespace rlfj {

// The MPI job this process belongs to: rank 0 of 1 unless it was started by
// mpirun (OMPI_COMM_WORLD_SIZE, PMIX_RANK or PMI_SIZE in the environment), in
// which case MPI is initialised here and finalised in the destructor. Only
// the thread that made it calls MPI (MPI_THREAD_FUNNELED is not needed).
// Only the world that initialised MPI finalises it, so a gain search can hold
// one for the whole job while each of its sweeps makes its own.
class MpiWorld {
 public:
  // Throws std::runtime_error when started by mpirun but rlfj was built
  // without MPI (RLFJ_HAVE_MPI; libopenmpi-dev was not found).
  MpiWorld();
  ~MpiWorld();
  MpiWorld(const MpiWorld&) = delete;
  MpiWorld& operator=(const MpiWorld&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool active() const { return active_; }
  // Whether this build can run under mpirun.
  static bool Available();

  void Barrier();
  // True when `ok` is true on every rank (a collective: every rank must call it).
  bool AllTrue(bool ok);
  // The sum of `value` over the ranks (a collective).
  long Sum(long value);
  // Ends every rank of the job (after one rank failed on its own).
  [[noreturn]] void Abort(int code);

 private:
  int rank_ = 0, size_ = 1;
  bool active_ = false;
  bool owns_ = false;  // this world called MPI_Init
};

}  // namespace rlfj

#endif  // RLFJ_SWEEP_MPI_WORLD_H_
