#include "identify/run_identification.h"

namespace rlfj::identify {

IdentifyOutcome RunIdentification(const RobotModel& robot, const IdentifyRequest& request) {
  IdentifyOutcome out;
  out.output_error = request.output_error;
  out.log = ReadExperimentLog(request.log, robot.dof, request.columns);
  out.signals = ProcessLog(out.log, request.signal, MinIdimSamples(robot));
  out.idim = IdentifyIdimLs(robot, out.signals, request.idim);
  if (request.output_error) out.oe = RefineOutputError(robot, out.log, out.signals, out.idim, request.oe);
  std::optional<ReferenceValues> run = RunFolderReference(robot, request.log);
  out.reference = run ? std::move(*run) : DescriptionReference(robot);
  out.adaptive = ReadAdaptiveEstimates(out.log, robot.num_base_params, RunFolderKnownKm(request.log));
  return out;
}

ReportInput MakeReportInput(const RobotModel& robot, const IdentifyOutcome& outcome, const std::string& command) {
  ReportInput in;
  in.robot = &robot;
  in.log = &outcome.log;
  in.signals = &outcome.signals;
  in.result = &outcome.result();
  if (outcome.output_error) in.idim = &outcome.idim;
  in.reference = outcome.reference;
  in.adaptive = outcome.adaptive;
  in.command = command;
  return in;
}

}  // namespace rlfj::identify
