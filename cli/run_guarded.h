#ifndef RLFJ_CLI_RUN_GUARDED_H_
#define RLFJ_CLI_RUN_GUARDED_H_

#include <functional>
#include <iostream>

#include "core/input_error.h"

namespace rlfj::cli {

// Runs a command, turning exceptions into one "rlfj: error: ..." line and an
// exit code: 2 for bad input (file, line and key named), 1 for other failures.
inline int RunGuarded(const std::function<int()>& body) {
  try {
    return body();
  } catch (const InputError& e) {
    std::cerr << "rlfj: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "rlfj: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace rlfj::cli

#endif  // RLFJ_CLI_RUN_GUARDED_H_
