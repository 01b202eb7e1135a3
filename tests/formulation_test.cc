// Alternative formulations of the same model output (codegen/model.h,
// Formulation): every candidate gives the same values (30-digit evaluation of
// each DAG at random states), the generator keeps the one with the fewest
// emitted flops, and meta.json records that choice.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>
#include <nlohmann/json.hpp>

#include "codegen/dag.h"
#include "codegen/description.h"
#include "codegen/model.h"
#include "core/uniform.h"

namespace rlfj {
using namespace rlfj::codegen;  // codegen/
namespace {

using GiNaC::ex;

class Formulations : public ::testing::TestWithParam<const char*> {};

TEST_P(Formulations, CandidatesAgreeAndTheSmallestIsKept) {
  const std::string robot = GetParam();
  const PlantDescription d = LoadDescription(std::string(RLFJ_SOURCE_DIR) + "/robots/" + robot + ".yaml");
  SymbolicModel m = BuildModel(d);
  ASSERT_FALSE(m.formulations.empty());
  GiNaC::Digits = 30;
  Uniform rnd(31);
  for (const Formulation& f : m.formulations) {
    ASSERT_GE(f.names.size(), 2u) << f.output;
    EXPECT_EQ(f.flops[f.kept], *std::min_element(f.flops.begin(), f.flops.end())) << f.output;
    for (int point = 0; point < 10; ++point) {
      GiNaC::exmap v;
      for (int i = 0; i < m.n; ++i) {
        v[m.q[i]] = GiNaC::numeric(rnd(-3, 3));
        v[m.qd[i]] = GiNaC::numeric(rnd(-2, 2));
        v[m.qdd[i]] = GiNaC::numeric(rnd(-2, 2));
        v[m.q3[i]] = GiNaC::numeric(rnd(-2, 2));  // Ẏ, Ÿ
        v[m.q4[i]] = GiNaC::numeric(rnd(-2, 2));
      }
      for (size_t j = 0; j < m.theta.size(); ++j) v[m.theta[j]] = GiNaC::numeric(rnd(-1, 1));
      std::map<size_t, ex> cache;
      std::vector<std::vector<double>> values(f.names.size());
      double scale = 0;
      for (size_t c = 0; c < f.names.size(); ++c)
        for (const ex& e : f.values[c]) {
          values[c].push_back(GiNaC::ex_to<GiNaC::numeric>(m.dag.Evaluate(e, v, cache)).to_double());
          scale = std::max(scale, std::abs(values[c].back()));
        }
      for (size_t c = 1; c < f.names.size(); ++c) {
        ASSERT_EQ(values[c].size(), values[0].size());
        for (size_t k = 0; k < values[0].size(); ++k)
          EXPECT_LE(std::abs(values[c][k] - values[0][k]), 1e-20 * scale)
              << robot << " " << f.output << ": " << f.names[c] << " vs " << f.names[0] << " at entry " << k;
      }
    }
  }
  GiNaC::Digits = 17;
  // meta.json says which candidate generated/<robot>/ was emitted from.
  std::ifstream in(std::string(RLFJ_SOURCE_DIR) + "/generated/" + robot + "/meta.json");
  const nlohmann::json meta = nlohmann::json::parse(in);
  ASSERT_EQ(meta.at("formulations").size(), m.formulations.size());
  for (size_t k = 0; k < m.formulations.size(); ++k) {
    const Formulation& f = m.formulations[k];
    const nlohmann::json& j = meta.at("formulations")[k];
    EXPECT_EQ(j.at("output"), f.output);
    EXPECT_EQ(j.at("kept"), f.names[f.kept]);
    for (size_t c = 0; c < f.names.size(); ++c) EXPECT_EQ(j.at("candidates")[c].at("flops"), f.flops[c]);
    std::printf("%s %s: kept %s (%zu flops)\n", robot.c_str(), f.output.c_str(), f.names[f.kept].c_str(),
                f.flops[f.kept]);
  }
}

// Grouping coefficients are polynomials in the description's exact constants
// (e.g. 0.4318² = 0.18645124 for the PUMA), so they must come out as small
// rationals — 1, not 1 − 1e-45 from the Gram–Schmidt round-off, which would
// cost a product per use in the generated code.
TEST_P(Formulations, BaseParameterCoefficientsAreExactRationals) {
  const std::string robot = GetParam();
  const PlantDescription d = LoadDescription(std::string(RLFJ_SOURCE_DIR) + "/robots/" + robot + ".yaml");
  const SymbolicModel m = BuildModel(d);
  for (const auto& terms : m.base.terms)
    for (const auto& [j, c] : terms) {
      ASSERT_TRUE(c.is_rational()) << d.parameters[j].name;
      EXPECT_LT(c.denom(), GiNaC::numeric(1000000000000LL)) << robot << " " << d.parameters[j].name << ": " << c;
    }
}

// Dag::Taylor against GiNaC's own series expansion of the expanded
// expression in t (an independent computation): products, a quotient, a
// square root, sin, cos and exp through two levels of nodes.
TEST(Taylor, CoefficientsMatchGiNaCSeries) {
  GiNaC::symbol x("x"), y("y"), t("t");
  Dag dag;
  const ex a = dag.Add(GiNaC::sin(x) * GiNaC::cos(2 * x + y));
  const ex b = dag.Add(a * a * GiNaC::exp(y) / (1 + x * x) + GiNaC::sqrt(2 + y * y));
  const int K = 3;
  const GiNaC::numeric x1(3, 7), x2(-2, 5), x3(1, 3), y1(5, 11), y2(1, 2), y3(-3, 4);
  Dag::Series along({{x, {x1, x2, x3}}, {y, {y1, y2, y3}}}, K);
  const std::vector<ex> c = dag.Taylor(b, along);
  ASSERT_EQ(c.size(), static_cast<size_t>(K + 1));
  const ex curve = dag.Expand(b).subs(GiNaC::exmap{{x, x + x1 * t + x2 * t * t + x3 * t * t * t},
                                                   {y, y + y1 * t + y2 * t * t + y3 * t * t * t}});
  const ex reference = curve.series(t == 0, K + 1);
  GiNaC::Digits = 30;
  const GiNaC::exmap point{{x, GiNaC::numeric(7, 10)}, {y, GiNaC::numeric(-3, 10)}};
  for (int k = 0; k <= K; ++k) {
    std::map<size_t, ex> cache;
    const double mine = GiNaC::ex_to<GiNaC::numeric>(dag.Evaluate(c[k], point, cache)).to_double();
    const double ref = GiNaC::ex_to<GiNaC::numeric>(GiNaC::evalf(reference.coeff(t, k).subs(point))).to_double();
    EXPECT_NEAR(mine, ref, 1e-14 * (1 + std::abs(ref))) << "coefficient " << k;
  }
  GiNaC::Digits = 17;
  // A function without a recurrence is refused, not silently wrong.
  Dag::Series s2({{x, {x1}}}, 1);
  EXPECT_THROW(dag.Taylor(dag.Add(GiNaC::log(1 + x * x) * y), s2), std::domain_error);
}

INSTANTIATE_TEST_SUITE_P(SerialChains, Formulations, ::testing::Values("puma560", "planar3", "imi2"),
                         [](const auto& info) { return std::string(info.param); });

}  // namespace
}  // namespace rlfj
