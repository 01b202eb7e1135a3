#ifndef RLFJ_SIM_H_
#define RLFJ_SIM_H_

// Public entry header: the plant of eq. (1), controllers, desired
// trajectories, scenarios and the closed-loop simulation (CVODE).
#include "rlfj/robot.h"
#include "runtime/controller.h"           // Controller
#include "runtime/controller_registry.h"  // MakeController, RegisterController
#include "runtime/plant.h"                // Plant, TrueParameters
#include "runtime/scenario.h"             // LoadScenario, ParseScenario
#include "runtime/simulator.h"            // Simulate
#include "runtime/trajectory.h"           // Trajectory

#endif  // RLFJ_SIM_H_
