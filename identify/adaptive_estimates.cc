#include "identify/adaptive_estimates.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "core/block_names.h"

namespace rlfj::identify {
namespace {

// The last values of the `count` columns of `prefix`, or false.
bool LastValues(const ExperimentLog& log, const std::string& prefix, int count, Eigen::VectorXd* v) {
  const std::vector<std::string> names = ResolveJointColumns(log.columns, prefix, count);
  if (names.empty()) return false;
  v->resize(count);
  for (int k = 0; k < count; ++k) {
    const size_t c = static_cast<size_t>(
        std::find(log.columns.begin(), log.columns.end(), names[static_cast<size_t>(k)]) - log.columns.begin());
    if (c >= log.last_row.size() || !std::isfinite(log.last_row[c])) return false;
    (*v)[k] = log.last_row[c];
  }
  return true;
}

}  // namespace

AdaptiveEstimates ReadAdaptiveEstimates(const ExperimentLog& log, int num_base_params,
                                        const std::vector<double>& known_K_m) {
  const int n = log.dof(), p = num_base_params;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  AdaptiveEstimates a;
  // The last line may be a row the reader dropped (rlfj simulate's t_final
  // after a shorter interval): take its own time.
  const size_t t_col =
      static_cast<size_t>(std::find(log.columns.begin(), log.columns.end(), log.time_column) - log.columns.begin());
  a.t = t_col < log.last_row.size() ? log.last_row[t_col] : log.t.back();
  Eigen::VectorXd v;
  if ((a.has_theta_L = LastValues(log, block::theta_L_hat, 3 * n, &v))) {
    a.J_L.resize(n), a.B_L.resize(n), a.K_m_L.resize(n);
    for (int i = 0; i < n; ++i) a.J_L[i] = v[3 * i], a.B_L[i] = v[3 * i + 1], a.K_m_L[i] = v[3 * i + 2];
  }
  if ((a.has_theta_f = LastValues(log, block::theta_f_hat, 3 * n, &v))) {
    a.J_f.resize(n), a.B_f.resize(n), a.K_m_f.resize(n);
    for (int i = 0; i < n; ++i) {
      const double inv_J = v[3 * i + 2];
      const bool ok = inv_J > 0;
      a.J_f[i] = ok ? 1 / inv_J : nan;
      a.B_f[i] = ok ? v[3 * i] / inv_J : nan;
      a.K_m_f[i] = ok ? v[3 * i + 1] / inv_J : nan;
    }
  }
  if ((a.has_Phi_v = p > 0 && LastValues(log, block::Phi_v_hat, n * p, &v))) {
    a.Phi_v = Eigen::Map<const Eigen::MatrixXd>(v.data(), p, n);
    a.theta_b.resize(p, n);
    a.K_m_known = !a.has_theta_L && static_cast<int>(known_K_m.size()) == n;
    for (int i = 0; i < n; ++i)
      a.theta_b.col(i) =
          (a.has_theta_L ? a.K_m_L[i] : a.K_m_known ? known_K_m[static_cast<size_t>(i)] : nan) * a.Phi_v.col(i);
  }
  return a;
}

std::vector<double> RunFolderKnownKm(const std::string& log_path) {
  std::ifstream in(std::filesystem::path(log_path).parent_path() / "meta.json");
  if (!in) return {};
  const nlohmann::json meta = nlohmann::json::parse(in, nullptr, false);
  const nlohmann::json::json_pointer at("/controller/gains/K_m");
  if (meta.is_discarded() || !meta.contains(at) || !meta[at].is_array()) return {};
  std::vector<double> K_m;
  for (const auto& v : meta[at]) {
    if (!v.is_number()) return {};
    K_m.push_back(v.get<double>());
  }
  return K_m;
}

}  // namespace rlfj::identify
