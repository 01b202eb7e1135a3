#include "identify/report.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "core/block_names.h"
#include "core/output_folder.h"

namespace rlfj::identify {
namespace {

using Json = nlohmann::json;

// (value − reference)/|reference|; NaN when the reference is 0 or unknown.
double RelativeError(double value, double reference) {
  return reference != 0 && std::isfinite(reference) ? (value - reference) / std::abs(reference)
                                                    : std::numeric_limits<double>::quiet_NaN();
}

Json Number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

// −0 (a zero estimate times a negative one) is shown as 0.
std::string Num(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v == 0 ? 0.0 : v) : "—"; }
std::string Sigma(double v) { return std::isfinite(v) ? fmt::format("{:.3g}", v) : "—"; }
std::string Percent(double v) { return std::isfinite(v) ? fmt::format("{:+.3g} %", 100 * v) : "—"; }

// The adaptive estimate of parameter j (J, B or K_m of some joint) from θ̂_L
// (from_f false) or θ̂_f; NaN for θ_b entries and absent blocks.
double Adaptive(const ReportInput& in, int j, bool from_f) {
  const ParameterLayout& l = in.result->layout;
  const AdaptiveEstimates& a = in.adaptive;
  if (j < l.num_base || !(from_f ? a.has_theta_f : a.has_theta_L)) return std::numeric_limits<double>::quiet_NaN();
  const int block = (j - l.num_base) / l.dof, i = (j - l.num_base) % l.dof;
  const Eigen::VectorXd& v = block == 0   ? (from_f ? a.J_f : a.J_L)
                             : block == 1 ? (from_f ? a.B_f : a.B_L)
                                          : (from_f ? a.K_m_f : a.K_m_L);
  return v[i];
}

double Reference(const ReportInput& in, int j) {
  return in.reference ? in.reference->x[j] : std::numeric_limits<double>::quiet_NaN();
}

// The estimate of θ_b entry j from block i of Φ̂_v (K̂_mi Φ̂_v,i); NaN for
// J, B, K_m entries.
double AdaptiveThetaB(const ReportInput& in, int j, int i) {
  return j < in.result->layout.num_base ? in.adaptive.theta_b(j, i) : std::numeric_limits<double>::quiet_NaN();
}

// The reference of Φ_v entry (j, i) = θ_b,j / K_mi (eq. 20).
double ReferencePhiV(const ReportInput& in, int j, int i) {
  const ParameterLayout& l = in.result->layout;
  return Reference(in, j) / Reference(in, l.num_base + 2 * l.dof + i);
}

Json IdentificationJson(const Identification& id) {
  Json residuals = Json::object();
  for (size_t e = 0; e < id.residual_rms.size(); ++e) residuals[id.residual_names[e]] = id.residual_rms[e];
  Json weakest = Json::array();
  for (const WeakDirection& w : id.weakest)
    weakest.push_back({{"relative_singular_value", Number(w.relative_singular_value)},
                       {"parameters", w.names},
                       {"coefficients", w.coefficients}});
  return {{"method", id.method},
          {"samples", id.samples},
          {"equations", id.equations},
          {"condition_number", Number(id.condition_number)},
          {"weakest_directions", weakest},
          {"solver", id.solver_report},
          {"iterations", id.iterations},
          {"seconds", id.seconds},
          {"residual_rms", residuals},
          {"mass_matrix",
           {{"samples_checked", id.mass_matrix.samples},
            {"not_positive_definite", id.mass_matrix.not_positive_definite},
            {"min_eigenvalue", Number(id.mass_matrix.min_eigenvalue)}}}};
}

}  // namespace

Json ReportJson(const ReportInput& in) {
  const ExperimentLog& log = *in.log;
  const ProcessedSignals& s = *in.signals;
  const Identification& id = *in.result;
  Json j;
  j["robot"] = in.robot->name;
  j["command"] = in.command;
  j["log"] = {
      {"file", log.file},
      {"rows", log.samples()},
      {"dropped_trailing_rows", log.dropped_trailing_rows},
      {"t_first", log.t.front()},
      {"t_last", log.t.back()},
      {"sample_rate_hz", s.sample_rate_hz},
      {"zoh_period", log.zoh_period},
      {"columns", {{"t", log.time_column}, {"q", log.q_columns}, {"q_m", log.q_m_columns}, {"u", log.u_columns}}}};
  j["signal_processing"] = {
      {"filter", fmt::format("Butterworth order {}, zero phase (forward-backward)", s.filter_order)},
      {"excitation_bandwidth_hz", Number(s.bandwidth_hz)},
      {"cutoff_hz", s.cutoff_hz},
      {"decimation", s.decimation},
      {"window_rows", s.window_samples},
      {"edge_rows", s.edge_samples},
      {"saturated_rows", s.saturated_samples},
      {"rejected_rows", s.rejected_samples},
      {"samples", s.samples()}};
  j["identification"] = IdentificationJson(id);
  if (in.idim) j["idim_ls"] = IdentificationJson(*in.idim);
  j["reference"] = in.reference ? Json(in.reference->source) : Json(nullptr);
  const ParameterLayout& l = id.layout;
  j["adaptive"] = {{block::theta_L_hat, in.adaptive.has_theta_L},
                   {block::theta_f_hat, in.adaptive.has_theta_f},
                   {block::Phi_v_hat, in.adaptive.has_Phi_v},
                   {"t", in.adaptive.t}};
  if (in.adaptive.has_Phi_v) {
    j["adaptive"]["note"] =
        "theta_b estimate of block i = K_m_i (from theta_L_hat) * Phi_v_hat block i; Phi_v reference = theta_b / K_m_i";
    Json phi = Json::array();
    for (int i = 0; i < l.dof; ++i)
      for (int b = 0; b < l.num_base; ++b) {
        const double ref = ReferencePhiV(in, b, i);
        phi.push_back({{"name", fmt::format("{}[{}]", block::Phi_v_hat, i * l.num_base + b)},
                       {"block", i + 1},
                       {"parameter", l.names[static_cast<size_t>(b)]},
                       {"value", in.adaptive.Phi_v(b, i)},
                       {"reference", Number(ref)},
                       {"relative_error", Number(RelativeError(in.adaptive.Phi_v(b, i), ref))}});
      }
    j["adaptive"]["Phi_v"] = phi;
  }
  Json params = Json::array();
  for (int k = 0; k < l.size(); ++k) {
    const double ref = Reference(in, k);
    Json p = {{"name", l.names[static_cast<size_t>(k)]},
              {"identified", id.value[k]},
              {"std_dev", Number(id.std_dev[k])},
              {"at_bound", static_cast<bool>(id.at_bound[static_cast<size_t>(k)])},
              {"reference", Number(ref)},
              {"relative_error", Number(RelativeError(id.value[k], ref))}};
    if (!l.expressions[static_cast<size_t>(k)].empty()) p["expression"] = l.expressions[static_cast<size_t>(k)];
    if (in.idim) p["idim_ls"] = in.idim->value[k];
    for (const bool from_f : {false, true}) {
      const double a = Adaptive(in, k, from_f);
      if (!std::isnan(a) || (k >= l.num_base && (from_f ? in.adaptive.has_theta_f : in.adaptive.has_theta_L))) {
        const std::string key = from_f ? "adaptive_theta_f" : "adaptive_theta_L";
        p[key] = Number(a);
        p[key + "_relative_error"] = Number(RelativeError(a, ref));
      }
    }
    if (in.adaptive.has_Phi_v && k < l.num_base) {
      Json blocks = Json::array();
      for (int i = 0; i < l.dof; ++i) {
        const double a = AdaptiveThetaB(in, k, i);
        blocks.push_back({{"block", i + 1}, {"value", Number(a)}, {"relative_error", Number(RelativeError(a, ref))}});
      }
      p["adaptive_Phi_v"] = blocks;
    }
    params.push_back(p);
  }
  j["parameters"] = params;
  return j;
}

namespace {

// "## Data": the log, its columns, the hold, the filter and the samples used.
std::string DataSection(const ReportInput& in) {
  const ExperimentLog& log = *in.log;
  const ProcessedSignals& s = *in.signals;
  const Identification& id = *in.result;
  std::string md;
  md += "## Data\n\n";
  md += fmt::format("- log: `{}`, {} rows, t = {:.6g} .. {:.6g} s, {:.6g} Hz", log.file, log.samples(), log.t.front(),
                    log.t.back(), s.sample_rate_hz);
  if (log.dropped_trailing_rows) md += fmt::format(" ({} trailing row(s) dropped)", log.dropped_trailing_rows);
  md += "\n";
  auto join = [](const std::vector<std::string>& v) {
    std::string r;
    for (const auto& x : v) r += (r.empty() ? "" : ", ") + x;
    return r;
  };
  md += fmt::format("- columns: t = `{}`, q = `{}`, q_m = `{}`, u = `{}`\n", log.time_column, join(log.q_columns),
                    join(log.q_m_columns), join(log.u_columns));
  if (log.zoh_period > 0)
    md +=
        fmt::format("- torque held for {:.6g} s per sample (zero-order hold): shifted by half of it\n", log.zoh_period);
  md += fmt::format("- filter: Butterworth order {} forward-backward (zero phase), cut-off {:.4g} Hz", s.filter_order,
                    s.cutoff_hz);
  if (s.bandwidth_hz > 0) md += fmt::format(" (excitation bandwidth {:.4g} Hz)", s.bandwidth_hz);
  md += fmt::format("; central differences; decimation {}; {} edge rows discarded at each end", s.decimation,
                    s.edge_samples);
  if (s.rejected_samples)
    md += fmt::format("; {} rows near torque saturation rejected ({} saturated)", s.rejected_samples,
                      s.saturated_samples);
  md += fmt::format("\n- samples used: {} ({} equations)\n\n", id.samples, id.equations);

  return md;
}

// "## Method": solver, conditioning, the M(q) check, residuals, time.
std::string MethodSection(const Identification& id) {
  std::string md;
  md += "## Method\n\n";
  md += fmt::format("- {}: {}\n", id.method, id.solver_report);
  md += fmt::format("- condition number of the column-scaled regressor/Jacobian: {:.4g}\n", id.condition_number);
  if (!id.weakest.empty()) {
    md += "- least-determined combinations (singular value / largest: direction in physical units):";
    for (size_t i = 0; i < id.weakest.size(); ++i)
      md += fmt::format("{} {:.3g}: {}", i == 0 ? "" : ";", id.weakest[i].relative_singular_value,
                        FormatDirection(id.weakest[i]));
    md += "\n";
  }
  md += fmt::format("- M(q) positive definite at {} of {} checked samples (smallest eigenvalue {:.4g} kg m^2)\n",
                    id.mass_matrix.samples - id.mass_matrix.not_positive_definite, id.mass_matrix.samples,
                    id.mass_matrix.min_eigenvalue);
  md += "- residual RMS:";
  for (size_t e = 0; e < id.residual_rms.size(); ++e)
    md += fmt::format(" {} {:.3g}{}", id.residual_names[e], id.residual_rms[e],
                      e + 1 < id.residual_rms.size() ? "," : "");
  md += id.method == "output-error" ? " rad\n" : " N m\n";
  md += fmt::format("- time: {:.3g} s\n\n", id.seconds);

  return md;
}

// The adaptive controller's estimates: how they are mapped back, and Φ̂_v.
std::string AdaptiveNotes(const ReportInput& in, bool adaptive) {
  const ParameterLayout& l = in.result->layout;
  std::string md;
  if (adaptive && in.adaptive.K_m_known)
    md += fmt::format(
        "\nAdaptive estimates: the controller's Φ̂_v at t = {:.6g} s (Φ̂_v = K_mx⁻¹ θ_x, eq. 20: block i estimates "
        "θ_b/K_mi), mapped back with the K_m the controller knows (the run's meta.json, controller.gains.K_m; the "
        "OFB has no θ̂_L). The update law only drives the tracking error to zero; the estimates converge to the "
        "truth only under persistent excitation of their regressors.\n",
        in.adaptive.t);
  else if (adaptive)
    md += fmt::format(
        "\nAdaptive estimates: the PSFB controller's values at t = {:.6g} s, mapped back (θ̂_L = (J, B, K_m) "
        "directly; θ̂_f = (B/J, K_m/J, 1/J): J = 1/θ̂_f3, B = θ̂_f1/θ̂_f3, K_m = θ̂_f2/θ̂_f3; Φ̂_v = K_mx⁻¹ θ_x "
        "(eq. 20): block i estimates θ_b/K_mi, so K̂_mi Φ̂_v,i with K̂_mi from θ̂_L is block i's own estimate of "
        "θ_b). The update laws only drive the tracking error to zero; the estimates converge to the truth only "
        "under persistent excitation of their regressors.\n",
        in.adaptive.t);
  if (in.adaptive.has_Phi_v) {
    md += "\n| Φ̂_v entry | block | of | value | reference θ_b/K_mi | error |\n|---|---|---|---|---|---|\n";
    for (int i = 0; i < l.dof; ++i)
      for (int b = 0; b < l.num_base; ++b) {
        const double v = in.adaptive.Phi_v(b, i), ref = ReferencePhiV(in, b, i);
        md += fmt::format("| {}[{}] | {} | {} | {} | {} | {} |\n", block::Phi_v_hat, i * l.num_base + b, i + 1,
                          l.names[static_cast<size_t>(b)], Num(v), Num(ref), Percent(RelativeError(v, ref)));
      }
  }
  return md;
}

// "## Parameters": one row per parameter, with the adaptive estimates.
std::string ParameterSection(const ReportInput& in) {
  const Identification& id = *in.result;
  const ParameterLayout& l = id.layout;
  std::string md;
  md += "## Parameters\n\n";
  md += in.reference ? fmt::format("Reference: {}.\n\n", in.reference->source) : "No reference values.\n\n";
  const bool adaptive = in.adaptive.has_theta_L || in.adaptive.has_theta_f || in.adaptive.has_Phi_v;
  const int phi_blocks = in.adaptive.has_Phi_v ? l.dof : 0;
  md += "| parameter | in θ | identified | σ | reference | error |";
  if (in.idim) md += " IDIM-LS |";
  const char* K_m = in.adaptive.K_m_known ? "K_m" : "K̂_m";  // known (the OFB's) or estimated (θ̂_L)
  for (int i = 0; i < phi_blocks; ++i) md += fmt::format(" adaptive {0}{1} Φ̂_v,{1} | error |", K_m, i + 1);
  if (in.adaptive.has_theta_L) md += " adaptive θ̂_L | error |";
  if (in.adaptive.has_theta_f) md += " adaptive θ̂_f | error |";
  md += "\n|---|---|---|---|---|---|";
  if (in.idim) md += "---|";
  for (int i = 0; i < phi_blocks; ++i) md += "---|---|";
  if (in.adaptive.has_theta_L) md += "---|---|";
  if (in.adaptive.has_theta_f) md += "---|---|";
  md += "\n";
  for (int k = 0; k < l.size(); ++k) {
    const double ref = Reference(in, k);
    md += fmt::format("| {} | {} | {}{} | {} | {} | {} |", l.names[static_cast<size_t>(k)],
                      l.expressions[static_cast<size_t>(k)], Num(id.value[k]),
                      id.at_bound[static_cast<size_t>(k)] ? " (at bound)" : "", Sigma(id.std_dev[k]), Num(ref),
                      Percent(RelativeError(id.value[k], ref)));
    if (in.idim) md += fmt::format(" {} |", Num(in.idim->value[k]));
    for (int i = 0; i < phi_blocks; ++i) {
      const double a = AdaptiveThetaB(in, k, i);
      md += k < l.num_base ? fmt::format(" {} | {} |", Num(a), Percent(RelativeError(a, ref))) : " | |";
    }
    for (const bool from_f : {false, true}) {
      if (!(from_f ? in.adaptive.has_theta_f : in.adaptive.has_theta_L)) continue;
      const double a = Adaptive(in, k, from_f);
      md += k < l.num_base ? " | |" : fmt::format(" {} | {} |", Num(a), Percent(RelativeError(a, ref)));
    }
    md += "\n";
  }
  return md + AdaptiveNotes(in, adaptive);
}

}  // namespace

std::string ReportMarkdown(const ReportInput& in) {
  const Identification& id = *in.result;
  std::string md = fmt::format("# Identification of {} ({})\n\n", in.robot->name, id.method);
  if (!in.command.empty()) md += fmt::format("`{}`\n\n", in.command);
  return md + DataSection(in) + MethodSection(id) + ParameterSection(in);
}

void WriteReport(const std::string& dir, const ReportInput& in, bool force) {
  OutputFolder folder(dir);
  if (!folder.TargetEmpty() && !force)
    throw std::runtime_error(folder.target() + " is not empty (--force replaces report.md and report.json there)");
  // Render both before writing either, so that a failure leaves no half report.
  const std::string json = ReportJson(in).dump(2) + "\n";
  const std::string md = ReportMarkdown(in);
  folder.WriteFile("report.json", json);
  folder.WriteFile("report.md", md);
  folder.KeepOtherEntries({"report.json", "report.md"});
  folder.Commit();
}

}  // namespace rlfj::identify
