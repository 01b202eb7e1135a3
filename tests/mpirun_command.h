#ifndef RLFJ_TESTS_MPIRUN_COMMAND_H_
#define RLFJ_TESTS_MPIRUN_COMMAND_H_

#include <string>

namespace rlfj {

// The shell prefix that runs a command on two local MPI ranks in the tests:
// root allowed (CI containers), --oversubscribe for 2-core machines.
// LSAN_OPTIONS=detect_leaks=0 reaches the ranks only: OpenMPI 4.1 keeps about
// 120 KB in 3 350 allocations of its own past MPI_Finalize (libmpi,
// libopen-pal and its unloaded components, which LeakSanitizer's stacks show
// as "<unknown module>", so no suppression can name them). ASan's other
// checks and UBSan stay on; without a sanitizer the variable is ignored.
inline std::string MpirunTwoRanks() {
  return "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 LSAN_OPTIONS=detect_leaks=0 "
         "mpirun -np 2 --oversubscribe ";
}

}  // namespace rlfj

#endif  // RLFJ_TESTS_MPIRUN_COMMAND_H_
