#ifndef RLFJ_CODEGEN_H_
#define RLFJ_CODEGEN_H_

// Public entry header: describe a robot (robots/*.yaml), derive its model
// symbolically (GiNaC) and emit generated/<robot>/.
#include "codegen/codegen.h"      // RenderRobot, WriteOutputDir
#include "codegen/description.h"  // LoadDescription, PlantDescription
#include "codegen/model.h"        // BuildModel, SymbolicModel

#endif  // RLFJ_CODEGEN_H_
