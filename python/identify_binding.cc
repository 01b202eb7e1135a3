// rlfj.identify: `rlfj identify` (IDIM-LS, optionally refined by output
// error) with report.json's fields as a dict.
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "identify/adaptive_estimates.h"
#include "identify/idim_ls.h"
#include "identify/log_reader.h"
#include "identify/output_error.h"
#include "identify/reference_values.h"
#include "identify/report.h"
#include "identify/signal_processing.h"
#include "python/bindings.h"

namespace rlfj::python {
namespace {

// "idim_ls" or "output_error" (the CLI's spellings with '-' are accepted).
std::string Method(std::string method) {
  for (char& c : method)
    if (c == '_') c = '-';
  if (method != "idim-ls" && method != "output-error")
    throw py::value_error("method: expected 'idim_ls' or 'output_error', got '" + method + "'");
  return method;
}

// The CLI's options (`rlfj identify --cutoff-factor 8` is cutoff_factor=8).
struct Options {
  identify::LogColumnSpec columns;
  identify::SignalOptions signal;
  identify::IdimOptions idim;
  identify::OutputErrorOptions oe;
};

Options ReadOptions(const py::kwargs& kwargs) {
  Options o;
  static const char* kKnown =
      "time_column, q_columns, q_m_columns, u_columns, zoh_period, cutoff, cutoff_factor, filter_order, decimation, "
      "t_start, t_end, torque_limit, saturation_margin, huber, rank_tolerance, segment_seconds, segments";
  for (const auto& [key_handle, value] : kwargs) {
    const std::string key = py::str(key_handle);
    if (key == "time_column") o.columns.time = value.cast<std::string>();
    else if (key == "q_columns") o.columns.q = value.cast<std::string>();
    else if (key == "q_m_columns") o.columns.q_m = value.cast<std::string>();
    else if (key == "u_columns") o.columns.u = value.cast<std::string>();
    else if (key == "zoh_period") o.columns.zoh_period = value.cast<double>();
    else if (key == "cutoff") o.signal.cutoff_hz = value.cast<double>();
    else if (key == "cutoff_factor") o.signal.cutoff_factor = value.cast<double>();
    else if (key == "filter_order") o.signal.filter_order = value.cast<int>();
    else if (key == "decimation") o.signal.decimation = value.cast<int>();
    else if (key == "t_start") o.signal.t_start = value.cast<double>();
    else if (key == "t_end") o.signal.t_end = value.cast<double>();
    else if (key == "torque_limit") o.signal.torque_limit = value.cast<std::vector<double>>();
    else if (key == "saturation_margin") o.signal.saturation_margin = value.cast<double>();
    else if (key == "huber") o.idim.huber_delta = value.cast<double>();
    else if (key == "rank_tolerance") o.idim.rank_tolerance = value.cast<double>();
    else if (key == "segment_seconds") o.oe.segment_seconds = value.cast<double>();
    else if (key == "segments") o.oe.max_segments = value.cast<int>();
    else throw py::type_error("identify: unknown option '" + key + "' (known: " + kKnown + ")");
  }
  // The CLI's range check of --filter-order (CLI::Range(1, 12)).
  if (o.signal.filter_order < 1 || o.signal.filter_order > 12)
    throw py::value_error("filter_order: expected 1 to 12");
  return o;
}

py::dict Identify(const py::object& log_arg, const py::object& robot_arg, const std::string& method_arg,
                  const py::object& out, bool force, const py::kwargs& kwargs) {
  using namespace identify;
  const std::string method = Method(method_arg);
  const py::module_ os = py::module_::import("os");
  const std::string log_path = os.attr("fspath")(log_arg).cast<std::string>();
  const RobotModel& robot = RobotArgument(robot_arg);
  const Options o = ReadOptions(kwargs);
  const std::string out_dir = out.is_none() ? "" : os.attr("fspath")(out).cast<std::string>();
  nlohmann::json report;
  {
    py::gil_scoped_release release;
    // The sequence of `rlfj identify` (cli/identify_command.cc).
    const ExperimentLog log = ReadExperimentLog(log_path, robot.dof, o.columns);
    const ProcessedSignals signals = ProcessLog(log, o.signal, MinIdimSamples(robot));
    const Identification idim = IdentifyIdimLs(robot, signals, o.idim);
    Identification oe;
    if (method == "output-error") oe = RefineOutputError(robot, log, signals, idim, o.oe);
    const Identification& result = method == "output-error" ? oe : idim;
    ReportInput in;
    in.robot = &robot;
    in.log = &log;
    in.signals = &signals;
    in.result = &result;
    if (method == "output-error") in.idim = &idim;
    in.reference = RunFolderReference(robot, log_path);
    if (!in.reference) in.reference = DescriptionReference(robot);
    in.adaptive = ReadAdaptiveEstimates(log, robot.num_base_params, RunFolderKnownKm(log_path));
    in.command = "rlfj.identify('" + log_path + "', '" + robot.name + "', method='" + method_arg + "')";
    report = ReportJson(in);
    if (!out_dir.empty()) WriteReport(out_dir, in, force);
  }
  py::dict d = ToPython(report);
  py::dict estimates, std_dev;
  for (const auto& p : report["parameters"]) {
    const py::str name(p["name"].get<std::string>());
    estimates[name] = p["identified"].get<double>();
    std_dev[name] = p["std_dev"].is_number() ? py::object(py::float_(p["std_dev"].get<double>())) : py::none();
  }
  d["estimates"] = estimates;
  d["std_dev"] = std_dev;
  return d;
}

}  // namespace

void BindIdentify(py::module_& m) {
  m.def("identify", &Identify, py::arg("log"), py::arg("robot"), py::arg("method") = "idim_ls",
        py::arg("out") = py::none(), py::arg("force") = false,
        "rlfj identify: θ_b, J, B, K_m from a CSV log (rlfj simulate's log.csv, e.g. a SimulationResult's "
        "run_dir + '/log.csv') by IDIM-LS ('idim_ls') or IDIM-LS refined by output error ('output_error'). "
        "Returns report.json's fields as a dict, plus estimates and std_dev (dicts by parameter name); with `out`, "
        "also writes report.md and report.json there. Keyword options are the CLI's flags with '_' for '-': "
        "time_column, q_columns, q_m_columns, u_columns, zoh_period, cutoff (Hz), cutoff_factor, filter_order, "
        "decimation, t_start, t_end, torque_limit (list), saturation_margin, huber, rank_tolerance, "
        "segment_seconds, segments.");
}

}  // namespace rlfj::python
