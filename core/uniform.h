#ifndef RLFJ_CORE_UNIFORM_H_
#define RLFJ_CORE_UNIFORM_H_

#include <cstdint>
#include <random>

namespace rlfj {

// Uniform doubles in [lo, hi) that are the same on every platform:
// std::mt19937_64's output is fixed by the standard, the distributions are not.
class Uniform {
 public:
  explicit Uniform(uint64_t seed) : gen_(seed) {}
  double operator()(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(gen_() >> 11) * 0x1.0p-53;
  }

 private:
  std::mt19937_64 gen_;
};

}  // namespace rlfj

#endif  // RLFJ_CORE_UNIFORM_H_
