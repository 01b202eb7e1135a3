#include "cli/tune_command.h"

#include <filesystem>
#include <fmt/core.h>
#include <fmt/ranges.h>
#include <iostream>
#include <memory>

#include "runtime/scenario_gains.h"
#include "core/input_error.h"
#include "core/output_folder.h"
#include "verify/gain_tuning.h"

namespace rlfj::cli {
using namespace rlfj::verify;  // verify/

std::function<int()> AddTuneCommand(CLI::App& app) {
  struct Options {
    std::string scenario, out, scheme = "euler";
    double rate = 2500, max_factor = 10, along = 0;
    int evaluations = 4000;
    bool force = false, sampled_only = false;
    std::vector<double> q_d0;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("tune", "search PSFB or OFB gains that make the sampled-data loop stable at rest");
  cmd->add_option("scenario", o->scenario, "scenario with a psfb or ofb controller (its gains are the start)")
      ->required();
  cmd->add_option("-o,--output", o->out, "tuned scenario to write")->required();
  cmd->add_option("--rate", o->rate, "sample rate, Hz")->check(CLI::PositiveNumber);
  cmd->add_option("--scheme", o->scheme, "controller discretisation: euler, exact or backward")
      ->check(CLI::IsMember({"euler", "exact", "backward"}));
  cmd->add_option("--max-factor", o->max_factor, "each gain stays within [g0/F, g0*F]")->check(CLI::Range(1.0, 1e6));
  cmd->add_flag("--force", o->force, "overwrite OUT");
  cmd->add_option("--along", o->along,
                  "instead: score each candidate by simulating the scenario itself over this horizon (s)");
  cmd->add_option("--at", o->q_d0, "configuration held at rest (default: the scenario's q_d at t0)");
  cmd->add_flag("--sampled-only", o->sampled_only,
                "objective: the sampled loop's radius only (default: also the continuous loop's rightmost mode)");
  cmd->add_option("--evaluations", o->evaluations, "at most this many candidates")->check(CLI::PositiveNumber);
  return [o, cmd]() -> int {
    if (!*cmd) return -1;
    namespace fs = std::filesystem;
    if (fs::exists(o->out) && !o->force) throw std::runtime_error(o->out + ": exists; pass --force to overwrite it");
    const ScenarioGains sg = ReadScenarioGains(o->scenario);
    TuningOptions opt;
    opt.kind = sg.kind;
    if (sg.kind == "ofb") opt.blocks = kOfbTunedBlocks;
    opt.sample_rate = o->rate;
    opt.max_factor = o->max_factor;
    opt.scheme = o->scheme == "exact"      ? Discretisation::kExact
                 : o->scheme == "backward" ? Discretisation::kBackwardEuler
                                           : Discretisation::kForwardEuler;
    opt.max_evaluations = o->evaluations;
    opt.continuous_too = !o->sampled_only;
    const std::vector<double> q_d0 = o->q_d0.empty() ? ScenarioRestConfiguration(o->scenario) : o->q_d0;
    if (static_cast<int>(q_d0.size()) != sg.robot->dof)
      throw InputError("--at", 0, "", "expected " + std::to_string(sg.robot->dof) + " values");
    if (o->along > 0) {
      if (sg.kind != "psfb") throw std::runtime_error(o->scenario + ": --along is implemented for psfb and emk");
      const AlongResult a = TuneGainsAlong(o->scenario, sg.gains, o->along, q_d0, opt);
      std::string text = fmt::format(
          "rlfj tune --along {}: {} candidates simulated over {} s of {}; score {:.6g} -> {:.6g} ({})\n"
          "  (score: a run failing at t_f scores 1000 + (horizon end - t_f); a surviving one its max |e| in rad\n"
          "   over the last quarter; sets unstable at rest in the sampled loop are rejected)\n",
          o->along, a.evaluations, o->along, o->scenario, a.start_score, a.score,
          a.survived ? "survived" : "no candidate survived the horizon");
      for (const auto& c : a.changes) text += "  " + c + "\n";
      std::cout << text;
      return a.survived ? 0 : 1;
    }
    const TuningResult t = TuneGains(*sg.robot, sg.gains, q_d0, opt);

    const std::string tuned = TunedScenarioYaml(o->scenario, t.gains, o->rate);
    std::string header = fmt::format(
        "# Written by: rlfj tune {} -o {} --rate {} --scheme {} --max-factor {}\n"
        "# Objective: spectral radius of the sampled-data loop ({} Hz, {} controller step){} linearised\n"
        "#   at rest at q_d0 = [{}] (the held equilibrium), neutral adaptation modes excluded\n"
        "#   (verify/gain_tuning.h).\n"
        "# Constraints: each tuned gain within [g0/{}, g0*{}] of {}; adaptation gains untouched.\n"
        "# Method: deterministic compass search on log(g/g0), steps x2 halved to x1.01; {} evaluations.\n"
        "# Result: spectral radius {:.9f} -> {:.9f} +- {:.2g}{}; continuous rightmost mode {:.4g}{:+.4g}j rad/s,\n"
        "#   fastest |lambda| {:.4g} 1/s. Changes:\n",
        o->scenario, o->out, o->rate, o->scheme, o->max_factor, o->rate, DiscretisationName(opt.scheme),
        opt.continuous_too ? " and the continuous loop's exp(T Re lambda)" : "", fmt::join(q_d0, ", "),
        o->max_factor, o->max_factor, o->scenario, t.evaluations, t.start_radius, t.radius,
        t.sampled.spectral_radius_error,
        t.sampled.verdict_uncertain ? " (UNCERTAIN: 1 is within the bound)" : "", t.continuous.rightmost.real(), t.continuous.rightmost.imag(), t.continuous.fastest);
    for (const auto& c : t.changes) header += "#   " + c + "\n";
    header += fmt::format(
        "# Rest point of the result: |f(X0)| = {:.3g}, {:.2g} times what one ulp of every state changes in f: {}\n",
        t.continuous.equilibrium_residual, t.continuous.residual_in_ulps,
        t.continuous.equilibrium_residual == 0 ? "an equilibrium"
        : t.continuous.at_rounding()           ? "an equilibrium to rounding (the gains amplify it)"
                                               : "NOT an equilibrium (the modes describe the local vector field only)");
    WriteOutputFile(o->out, header + tuned);
    std::cout << header;
    return t.radius < 1 ? 0 : 1;
  };
}

}  // namespace rlfj::cli
