#ifndef RLFJ_DEPLOY_CONTROLLER_SOURCES_H_
#define RLFJ_DEPLOY_CONTROLLER_SOURCES_H_

#include <string_view>
#include <vector>

namespace rlfj::deploy {

// The text of one generated controller header and of its robot's meta.json,
// as this build compiled them (embedded by deploy/embed_controllers.cmake):
// the export is emitted from the code the simulator runs, wherever the
// binary is run from.
struct ControllerSource {
  std::string_view robot;   // generated/<robot>
  std::string_view kind;    // psfb or ofb
  std::string_view header;  // generated/<robot>/<kind>.hpp
  std::string_view meta;    // generated/<robot>/meta.json
};

// Every embedded controller, by robot then kind.
const std::vector<ControllerSource>& ControllerSources();

}  // namespace rlfj::deploy

#endif  // RLFJ_DEPLOY_CONTROLLER_SOURCES_H_
