#ifndef RLFJ_RUNTIME_SCENARIO_H_
#define RLFJ_RUNTIME_SCENARIO_H_

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "core/yaml_field.h"
#include "runtime/accuracy_options.h"
#include "runtime/controller.h"
#include "runtime/plant.h"
#include "runtime/robot_model.h"
#include "runtime/simulator.h"
#include "runtime/trajectory.h"

namespace rlfj {

// An experiment read from scenarios/*.yaml, ready to simulate.
//
//   name: paper_imi2                  # optional (default: the file's stem)
//   description: free text            # optional
//   robot: imi2                       # a generated robot (generated/<robot>)
//   controller:
//     name: rigid_pd                  # a registered controller (controller_registry.h)
//     gains: {...}                    # checked by that controller's factory
//   trajectory:
//     type: smooth_start_chirp        # eq. (98) as printed; or smooth_start_envelope:
//     amplitude: 1.0                  #   A, ω, c: one value or one per joint
//     omega: 2.5                      #   (defaults 1.0 rad, 2.5 rad/s, 0.01 1/s^4)
//     c: 0.01
//     # type: fourier   -> omega_f: 0.4, joints: [{offset: 0, a: [..], b: [..]}, ...],
//     #                    optionally c: 0.1 (the excursion times 1 − e^{−c t⁴}: a start at rest)
//     # type: expression -> q_d: ["0.5*sin(2*t)", ...]  (GiNaC syntax in t)
//   duration: 60                      # s (t0: 0 by default)
//   mode: continuous                  # or sampled
//   sample_rate: 2500                 # Hz        } sampled mode only
//   controller_discretisation: euler  # or exact  }
//   inter_sample_method: adams        # or bdf     } (InterSampleMethod; bdf for
//                                     #           }  a field stiff within a period)
//   measurement:                      #           }
//     link_counts_per_rev: 20000      #           } (0 = exact)
//     motor_counts_per_rev: 0         #           }
//     link_noise_std: 0               # rad       }
//     motor_noise_std: 0              # rad       }
//     seed: 1                         #           }
//   torque_limit: [50, 10]            # N m       }
//   initial_state: {q: [..], qdot: [..], q_m: [..], q_mdot: [..]}  # any subset; the rest
//                                     # from the desired motion (see InitialState)
//   initial_state: held_equilibrium   # or: at rest at q_d(t0), q_m = q + K_m^-1 G(q), the
//                                     # controller's states settled (InitialState)
//   tolerances: {rtol: 1e-10, atol: 1e-10, max_steps: 200000}    # atol: one value or one
//                                     # per closed-loop state
//                                     # stability_limit_detection: false (CVODE BDF's
//                                     # STALD; SimulationOptions)
//   plant:                            # overrides of the true plant (mismatch studies)
//     theta: {t4: 0.8}                # by parameter name
//     J: [..]                         # B, K_m likewise; one value or one per joint
//   outputs: {log_rate: 100, steady_state_window: 10, plots: true, max_log_bytes: 1e9}
//   accuracy: {check: auto, window: [t0, t1], tighten: 100}   # runtime/accuracy_options.h
//   stop_when: {max_abs_u: 1e6, max_abs_error: 10, max_wall_seconds: 3600}  # divergence
//                                     # guard (StopWhen); each positive and finite
//
// Every number is bounded (ScenarioLimits; the README's scenario schema
// lists them per key).

// The bounds of a scenario's numeric keys. Each keeps a run finite in time
// and in output, and every value well inside double range (no inf, no
// overflow when combined); they are far beyond any real experiment.
struct ScenarioLimits {
  static constexpr double kMaxDuration = 1e6;          // s: duration, |t0|, steady_state_window
  static constexpr double kMaxSampleRate = 1e6;        // Hz
  static constexpr double kMaxLogRate = 1e6;           // Hz
  static constexpr double kMaxSamples = 1e9;           // duration x sample_rate
  static constexpr long kMaxStepsPerInterval = 100000000;  // tolerances.max_steps
  static constexpr double kMinRtol = 1e-15, kMaxRtol = 0.1;
  static constexpr double kMinAtol = 1e-20, kMaxAtol = 1.0;
  static constexpr double kMaxAngle = 1e3;             // rad: amplitudes, offsets, initial q, noise std
  static constexpr double kMaxInitialState = 1e6;      // any initial_state entry
  static constexpr double kMaxFrequency = 1e5;         // rad/s: omega, omega_f
  static constexpr double kMaxStartRate = 1e6;         // 1/s^4: c
  static constexpr std::size_t kMaxHarmonics = 1000;   // fourier a, b
  static constexpr double kMaxPlantValue = 1e12;       // plant.theta, J, B, K_m
  static constexpr double kMaxTorque = 1e9;            // N m: torque_limit
  static constexpr double kMaxCountsPerRev = 1e12;     // encoder counts
  static constexpr double kDefaultLogBytesCap = 1e9;   // outputs.max_log_bytes
  static constexpr double kMinLogBytesCap = 1e3, kMaxLogBytesCap = 1e13;
  static constexpr double kLogBytesPerField = 25;      // "%.17g" and a comma, the widest a field gets
};

struct Scenario {
  std::string file;         // as given, for messages
  std::string source_text;  // the YAML, echoed into meta.json
  std::string name, description;
  const RobotModel* robot = nullptr;
  std::string controller_name;
  std::shared_ptr<const Controller> controller;
  std::string trajectory_type;
  std::shared_ptr<const Trajectory> trajectory;
  PlantParameters plant;                 // truth with the overrides applied
  std::vector<std::string> overridden;   // e.g. "theta.t4", "K_m"
  InitialState initial;
  SimulationOptions options;
  double steady_state_window = 10;  // s, for the Table I "maximum steady-state" figures
  bool plots = true;
  double max_log_bytes = ScenarioLimits::kDefaultLogBytesCap;  // the estimated log.csv may not exceed it
  AccuracyOptions accuracy;  // the run's own error estimate (runtime/accuracy.h)
};

// Reads and checks a scenario. Throws InputError naming the file, the line
// and the key for malformed YAML (strict: core/yaml_load.h), unknown keys,
// missing keys, bad or out-of-bounds values (ScenarioLimits), a run that
// would simulate nothing or log more than max_log_bytes, a desired motion
// or controller output that is not finite at t0,
// unknown robots/controllers/trajectory types, sampled-only keys in
// continuous mode, and sizes that do not match the robot.
Scenario LoadScenario(const std::string& path);

// The same from text; `file` is used in messages and as the default name.
Scenario ParseScenario(const std::string& text, const std::string& file);

// The scenario's `robot` key: the generated robot it names (InputError at
// the key for a missing key or an unknown robot).
const RobotModel& ReadScenarioRobot(const YamlField& root);
// The same from a YAML tree already loaded (by LoadYamlStrict) and possibly
// edited, e.g. a sweep task's base scenario with its overrides applied;
// `text` is what Scenario::source_text echoes.
Scenario ParseScenarioNode(const YAML::Node& root, const std::string& file, const std::string& text);

}  // namespace rlfj

#endif  // RLFJ_RUNTIME_SCENARIO_H_
