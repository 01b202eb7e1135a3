#ifndef RLFJ_RUNTIME_ROBOT_MODULE_ABI_H_
#define RLFJ_RUNTIME_ROBOT_MODULE_ABI_H_

// The ABI stamp of a loadable robot module (runtime/robot_module.h). A module
// hands a RobotModel (std::string, std::vector) to the program that loads it,
// which is only sound when both were compiled against the same RobotModel
// layout by compatible C++ compilers and standard libraries. The stamp is a
// macro, not a function, so that it is evaluated where it is compiled: the
// module's copy describes the module, the loader's copy the loader.
#include <string>

#include "runtime/robot_model.h"

// Raise when RobotModel, ModelFunctions or GeneratedControllerInfo change.
#define RLFJ_ROBOT_MODULE_ABI_VERSION 2

#define RLFJ_MODULE_STR2(x) #x
#define RLFJ_MODULE_STR(x) RLFJ_MODULE_STR2(x)
#define RLFJ_ROBOT_MODULE_ABI_STAMP                                                        \
  "rlfj-robot-module " RLFJ_MODULE_STR(RLFJ_ROBOT_MODULE_ABI_VERSION) "; gxx-abi " RLFJ_MODULE_STR( \
      __GXX_ABI_VERSION) "; cxx11-abi " RLFJ_MODULE_STR(_GLIBCXX_USE_CXX11_ABI) "; compiler " __VERSION__

// The symbols a module exports (C linkage, so that their names do not
// depend on the compiler's mangling).
#define RLFJ_MODULE_SYMBOL_ABI "rlfj_robot_module_abi"
#define RLFJ_MODULE_SYMBOL_SIZES "rlfj_robot_module_sizes"
#define RLFJ_MODULE_SYMBOL_SOURCES "rlfj_robot_module_sources"
#define RLFJ_MODULE_SYMBOL_MAKE "rlfj_robot_module_make"

// sizeof of the structs crossing the boundary, as one number the loader
// compares with its own (a layout change the version bump forgot).
#define RLFJ_ROBOT_MODULE_SIZES                                                                     \
  (sizeof(::rlfj::RobotModel) * 1000000ul + sizeof(::rlfj::GeneratedControllerInfo) * 1000ul + \
   sizeof(::rlfj::ModelFunctions<double>))

#endif  // RLFJ_RUNTIME_ROBOT_MODULE_ABI_H_
