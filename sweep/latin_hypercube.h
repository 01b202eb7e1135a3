#ifndef RLFJ_SWEEP_LATIN_HYPERCUBE_H_
#define RLFJ_SWEEP_LATIN_HYPERCUBE_H_

#include <cstdint>
#include <vector>

namespace rlfj {

// Points of the unit cube [0, 1]^dims for a gain search, the same on every
// platform (core/uniform.h, fixed mixing of the seeds).

// A Latin hypercube of n points: along every dimension each of the n
// equal slices holds exactly one point (a random permutation per dimension,
// a uniform position inside the slice).
std::vector<std::vector<double>> LatinHypercube(long n, int dims, std::uint64_t seed);

// `children` points around `parent`: parent + step * N(0, 1) per dimension,
// reflected back into [0, 1].
std::vector<std::vector<double>> GaussianChildren(const std::vector<double>& parent, long children, double step,
                                                  std::uint64_t seed);

}  // namespace rlfj

#endif  // RLFJ_SWEEP_LATIN_HYPERCUBE_H_
