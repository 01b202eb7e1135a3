#ifndef RLFJ_RUNTIME_ROBOT_MODEL_H_
#define RLFJ_RUNTIME_ROBOT_MODEL_H_

#include <complex>
#include <string>
#include <string_view>
#include <vector>

namespace rlfj {

// Pointers to one robot's generated model functions (generated/<robot>/model.hpp)
// for one Scalar type. All matrices are row-major; see model.hpp for each
// function's meaning.
template <typename Scalar>
struct ModelFunctions {
  void (*mass_matrix)(const Scalar* q, const Scalar* theta, Scalar* M) = nullptr;
  void (*coriolis_matrix)(const Scalar* q, const Scalar* qd, const Scalar* theta, Scalar* V_m) = nullptr;
  void (*gravity)(const Scalar* q, const Scalar* theta, Scalar* G) = nullptr;
  void (*coriolis_gravity)(const Scalar* q, const Scalar* qd, const Scalar* theta, Scalar* h) = nullptr;
  void (*friction)(const Scalar* qd, const Scalar* theta, Scalar* f) = nullptr;
  void (*inverse_dynamics)(const Scalar* q, const Scalar* qd, const Scalar* qdd, const Scalar* theta,
                           Scalar* tau) = nullptr;
  void (*regressor)(const Scalar* q, const Scalar* qd, const Scalar* qdd, Scalar* Y) = nullptr;
  void (*regressor_dot)(const Scalar* q, const Scalar* qd, const Scalar* qdd, const Scalar* q3d,
                        Scalar* Y_dot) = nullptr;
  void (*regressor_ddot)(const Scalar* q, const Scalar* qd, const Scalar* qdd, const Scalar* q3d,
                         const Scalar* q4d, Scalar* Y_ddot) = nullptr;
  void (*base_parameters)(const Scalar* theta, Scalar* theta_b) = nullptr;
  // M, V_m q̇ + G and F_d q̇ in one call (shared sin/cos and subexpressions).
  void (*evaluate_all)(const Scalar* q, const Scalar* qd, const Scalar* theta, Scalar* M, Scalar* h,
                       Scalar* f) = nullptr;
  // Only for descriptions that carry a printed V_m (for comparison).
  void (*printed_coriolis_matrix)(const Scalar* q, const Scalar* qd, const Scalar* theta, Scalar* V_m) = nullptr;
};

// Pointers to one of a robot's generated controllers (generated/<robot>/psfb.hpp,
// ofb.hpp), which share this interface; the output-feedback controller never
// reads q_m. derivative and intermediates return 0, or i+1 when the tanh
// filter output y_i has left (−1, 1).
template <typename Scalar>
struct GeneratedControllerFunctions {
  int (*derivative)(const Scalar* qd_jet, const Scalar* q, const Scalar* q_m, const Scalar* x, const Scalar* gains,
                    Scalar* u, Scalar* x_dot) = nullptr;
  int (*intermediates)(const Scalar* qd_jet, const Scalar* q, const Scalar* q_m, const Scalar* x,
                       const Scalar* gains, Scalar* out) = nullptr;
  void (*initial_state)(const Scalar* qd_jet, const Scalar* q, const Scalar* q_m, const Scalar* gains,
                        Scalar* x0) = nullptr;
};

// A contiguous named block of a flat array (states, gains, intermediates).
struct BlockInfo {
  std::string name;
  int offset = 0, rows = 1, cols = 1;
  int size() const { return rows * cols; }
};

// A generated controller's layouts (meta.json "psfb" / "ofb") and functions.
struct GeneratedControllerInfo {
  std::string kind;  // "psfb" or "ofb"
  bool available = false;
  int num_states = 0, num_gains = 0, num_intermediates = 0;
  std::vector<std::string> state_names, gain_names, intermediate_names;
  std::vector<BlockInfo> state_blocks, gain_blocks, intermediate_blocks;
  GeneratedControllerFunctions<double> f;
  GeneratedControllerFunctions<std::complex<double>> c;

  // The block called `name`; throws std::invalid_argument when there is none.
  static const BlockInfo& Find(const std::vector<BlockInfo>& blocks, std::string_view name);
};

// A generated robot as seen at run time: sizes, names, true values from its
// description, and its model functions for double and std::complex<double>
// (complex-step derivatives).
struct RobotModel {
  std::string name;
  std::string source_hash;
  // Where the registry found it: "built-in", "registered" (RegisterRobot) or
  // "module PATH" (runtime/robot_module.h); set by the registry, not by codegen.
  std::string origin;
  int dof = 0;
  int num_params = 0;       // p, size of θ
  int num_base_params = 0;  // p_b, size of θ_b
  std::vector<std::string> joint_names, param_names, base_param_names;
  std::vector<double> theta_true;
  std::vector<double> J, B, K_m;  // actuator diagonals, eq. (1)
  double J_bar = 0, K_m_bar = 0;  // Assumption 2
  ModelFunctions<double> f;
  ModelFunctions<std::complex<double>> c;
  // Available only when the description asked for them (`controllers:`).
  GeneratedControllerInfo psfb;  // Sections 3–4
  GeneratedControllerInfo ofb;   // Section 5 (docs/ofb.md)

  // psfb or ofb by kind; throws std::invalid_argument for another kind or
  // when the robot has no such generated controller.
  const GeneratedControllerInfo& Controller(std::string_view kind) const;
};

// The functions for one Scalar type, double or std::complex<double>, so that
// code templated on the scalar reads either through one path.
template <typename Scalar>
const ModelFunctions<Scalar>& Functions(const RobotModel& robot);
template <>
inline const ModelFunctions<double>& Functions(const RobotModel& robot) { return robot.f; }
template <>
inline const ModelFunctions<std::complex<double>>& Functions(const RobotModel& robot) { return robot.c; }

template <typename Scalar>
const GeneratedControllerFunctions<Scalar>& Functions(const GeneratedControllerInfo& controller);
template <>
inline const GeneratedControllerFunctions<double>& Functions(const GeneratedControllerInfo& controller) {
  return controller.f;
}
template <>
inline const GeneratedControllerFunctions<std::complex<double>>& Functions(const GeneratedControllerInfo& controller) {
  return controller.c;
}

// Every robot found in generated/ when the project was configured.
const std::vector<RobotModel>& Robots();

// The robot called `name`: a built-in one, one registered with RegisterRobot,
// or a loadable module found in generated/NAME/ or in RLFJ_ROBOT_PATH
// (runtime/robot_registry.h). Throws std::invalid_argument listing the known
// robots when there is none.
const RobotModel& FindRobot(std::string_view name);

}  // namespace rlfj

// Builds a RobotModel from the namespace rlfj::generated::ROBOT of a generated
// model.hpp. Used by the registry that CMake writes for each generated robot.
#define RLFJ_MODEL_FUNCTIONS(ns, T)                                                          \
  [] {                                                                                        \
    ::rlfj::ModelFunctions<T> fn;                                                             \
    fn.mass_matrix = &ns::mass_matrix<T>;                                                     \
    fn.coriolis_matrix = &ns::coriolis_matrix<T>;                                             \
    fn.gravity = &ns::gravity<T>;                                                             \
    fn.coriolis_gravity = &ns::coriolis_gravity<T>;                                           \
    fn.friction = &ns::friction<T>;                                                           \
    fn.inverse_dynamics = &ns::inverse_dynamics<T>;                                           \
    fn.regressor = &ns::regressor<T>;                                                         \
    fn.regressor_dot = &ns::regressor_dot<T>;                                                 \
    fn.regressor_ddot = &ns::regressor_ddot<T>;                                               \
    fn.base_parameters = &ns::base_parameters<T>;                                             \
    fn.evaluate_all = &ns::evaluate_all<T>;                                                   \
    fn.printed_coriolis_matrix = ns::kPrintedCoriolisMatrix<T>;                              \
    return fn;                                                                                \
  }()

// Everything of RLFJ_ROBOT_MODEL but the model functions, so that a loadable
// module can instantiate the functions for double and complex in separate
// translation units (compiled in parallel).
#define RLFJ_ROBOT_MODEL_DATA(robot)                                                                  \
  [] {                                                                                                \
    namespace g = ::rlfj::generated::robot;                                                           \
    ::rlfj::RobotModel m;                                                                             \
    m.name = g::kName;                                                                                \
    m.source_hash = g::kSourceHash;                                                                   \
    m.dof = g::kDof;                                                                                  \
    m.num_params = g::kNumParams;                                                                     \
    m.num_base_params = g::kNumBaseParams;                                                            \
    m.joint_names.assign(std::begin(g::kJointNames), std::end(g::kJointNames));                       \
    m.param_names.assign(std::begin(g::kParamNames), std::end(g::kParamNames));                       \
    m.base_param_names.assign(std::begin(g::kBaseParamNames), std::end(g::kBaseParamNames));          \
    m.theta_true.assign(std::begin(g::kThetaTrue), std::end(g::kThetaTrue));                          \
    m.J.assign(std::begin(g::kJ), std::end(g::kJ));                                                   \
    m.B.assign(std::begin(g::kB), std::end(g::kB));                                                   \
    m.K_m.assign(std::begin(g::kK_m), std::end(g::kK_m));                                             \
    m.J_bar = g::kJ_bar;                                                                              \
    m.K_m_bar = g::kK_m_bar;                                                                          \
    return m;                                                                                         \
  }()

#define RLFJ_ROBOT_MODEL(robot)                                                                       \
  [] {                                                                                                \
    namespace g = ::rlfj::generated::robot;                                                           \
    ::rlfj::RobotModel m = RLFJ_ROBOT_MODEL_DATA(robot);                                              \
    m.f = RLFJ_MODEL_FUNCTIONS(g, double);                                                            \
    m.c = RLFJ_MODEL_FUNCTIONS(g, std::complex<double>);                                              \
    return m;                                                                                         \
  }()

#define RLFJ_CONTROLLER_FUNCTIONS(ns, T)      \
  [] {                                        \
    ::rlfj::GeneratedControllerFunctions<T> fn; \
    fn.derivative = &ns::derivative<T>;       \
    fn.intermediates = &ns::intermediates<T>; \
    fn.initial_state = &ns::initial_state<T>; \
    return fn;                                \
  }()

// The GeneratedControllerInfo of namespace rlfj::generated::ROBOT::KIND
// without its functions (see RLFJ_ROBOT_MODEL_DATA).
#define RLFJ_CONTROLLER_INFO_DATA(robot, kind_)                                                          \
  [] {                                                                                                   \
    namespace g = ::rlfj::generated::robot::kind_;                                                       \
    ::rlfj::GeneratedControllerInfo info;                                                                \
    info.kind = #kind_;                                                                                  \
    info.available = true;                                                                               \
    info.num_states = g::kNumStates;                                                                     \
    info.num_gains = g::kNumGains;                                                                       \
    info.num_intermediates = g::kNumIntermediates;                                                       \
    info.state_names.assign(std::begin(g::kStateNames), std::end(g::kStateNames));                       \
    info.gain_names.assign(std::begin(g::kGainNames), std::end(g::kGainNames));                          \
    info.intermediate_names.assign(std::begin(g::kIntermediateNames), std::end(g::kIntermediateNames));  \
    for (const auto& b : g::kStateBlocks) info.state_blocks.push_back({b.name, b.offset, b.rows, b.cols}); \
    for (const auto& b : g::kGainBlocks) info.gain_blocks.push_back({b.name, b.offset, b.rows, b.cols});   \
    for (const auto& b : g::kIntermediateBlocks)                                                         \
      info.intermediate_blocks.push_back({b.name, b.offset, b.rows, b.cols});                            \
    return info;                                                                                         \
  }()

// The GeneratedControllerInfo of namespace rlfj::generated::ROBOT::KIND.
#define RLFJ_CONTROLLER_INFO(robot, kind_)                                                               \
  [] {                                                                                                   \
    namespace g = ::rlfj::generated::robot::kind_;                                                       \
    ::rlfj::GeneratedControllerInfo info = RLFJ_CONTROLLER_INFO_DATA(robot, kind_);                      \
    info.f = RLFJ_CONTROLLER_FUNCTIONS(g, double);                                                       \
    info.c = RLFJ_CONTROLLER_FUNCTIONS(g, std::complex<double>);                                         \
    return info;                                                                                         \
  }()

#endif  // RLFJ_RUNTIME_ROBOT_MODEL_H_
