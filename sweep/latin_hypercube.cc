#include "sweep/latin_hypercube.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/uniform.h"
#include "sweep/sweep_task.h"

namespace rlfj {
namespace {

// Back into [0, 1] by reflection at the faces (a step past a face lands inside).
double Reflect(double x) {
  x = std::fmod(std::abs(x), 2.0);
  return x > 1 ? 2 - x : x;
}

}  // namespace

std::vector<std::vector<double>> LatinHypercube(long n, int dims, std::uint64_t seed) {
  std::vector<std::vector<double>> p(static_cast<size_t>(n), std::vector<double>(static_cast<size_t>(dims)));
  for (int d = 0; d < dims; ++d) {
    std::vector<long> perm(static_cast<size_t>(n));
    for (long i = 0; i < n; ++i) perm[static_cast<size_t>(i)] = i;
    Uniform u(TaskSeed(seed, d));
    for (long i = n - 1; i > 0; --i) {  // Fisher-Yates
      const long j = std::min(i, static_cast<long>(u(0, 1) * static_cast<double>(i + 1)));
      std::swap(perm[static_cast<size_t>(i)], perm[static_cast<size_t>(j)]);
    }
    for (long i = 0; i < n; ++i)
      p[static_cast<size_t>(i)][static_cast<size_t>(d)] =
          (static_cast<double>(perm[static_cast<size_t>(i)]) + u(0, 1)) / static_cast<double>(n);
  }
  return p;
}

std::vector<std::vector<double>> GaussianChildren(const std::vector<double>& parent, long children, double step,
                                                  std::uint64_t seed) {
  Uniform u(seed);
  std::vector<std::vector<double>> out;
  for (long c = 0; c < children; ++c) {
    std::vector<double> z = parent;
    for (double& x : z) {
      // Box-Muller (std::normal_distribution differs between standard libraries).
      const double u1 = 1.0 - u(0, 1), u2 = u(0, 1);
      x = Reflect(x + step * std::sqrt(-2 * std::log(u1)) * std::cos(2 * std::numbers::pi * u2));
    }
    out.push_back(std::move(z));
  }
  return out;
}

}  // namespace rlfj
