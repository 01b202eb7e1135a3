// The exported trajectory generator (deploy/trajectory_export.h) against the
// runtime's trajectories, bit for bit over 60 s: the Fourier series of
// scenarios/adaptive_fourier_imi2.yaml compiled in as the scenario trajectory,
// and the chirp and envelope of eq. (98) for parameters given at run time.
// (The chirp as scenario trajectory is also checked at every sample of the
// export_equivalence runs.)
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>

#include "imi2_psfb.hpp"
#include "runtime/scenario.h"
#include "runtime/trajectory.h"

namespace rlfj {
namespace {

namespace ex = rlfj::exported::imi2::psfb;

bool SameBits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

template <typename Fill>
void ExpectSameJets(const Trajectory& runtime, Fill fill) {
  int mismatches = 0;
  for (int k = 0; k <= 60000; ++k) {
    const double t = 0.001 * k + 1e-4 * (k % 7);  // not only on a grid
    const TrajectoryJet<double> want = runtime.At(t);
    ex::Sample s{};
    fill(t, &s);
    for (int d = 0; d < 5; ++d)
      for (int i = 0; i < ex::kDof; ++i)
        if (!SameBits(s.qd_jet[d][i], want[d][i]) && mismatches++ < 5)
          ADD_FAILURE() << "t = " << t << ", d^" << d << " q_d" << i + 1 << ": export " << s.qd_jet[d][i]
                        << ", runtime " << want[d][i];
  }
  EXPECT_EQ(mismatches, 0);
}

TEST(ExportTrajectory, FourierScenarioTrajectoryIsTheRuntimes) {
  const Scenario s = LoadScenario("scenarios/adaptive_fourier_imi2.yaml");
  ASSERT_EQ(s.trajectory_type, "fourier");
  ExpectSameJets(*s.trajectory, [](double t, ex::Sample* out) { ex::scenario_trajectory(t, out); });
}

TEST(ExportTrajectory, SmoothStartChirpAndEnvelopeAreTheRuntimes) {
  const SmoothStartParameters p{{1.0, 0.5}, {2.5, 1.0}, {0.01, 0.2}};
  const ex::SmoothStart e{{1.0, 0.5}, {2.5, 1.0}, {0.01, 0.2}};
  ExpectSameJets(SmoothStartChirp(p), [&](double t, ex::Sample* out) { ex::smooth_start_chirp(&e, t, out); });
  ExpectSameJets(SmoothStartEnvelope(p), [&](double t, ex::Sample* out) { ex::smooth_start_envelope(&e, t, out); });
}

}  // namespace
}  // namespace rlfj
