#include "daemon/live.hpp"

#include <cstdio>

namespace rimu {

int run_live(const config::DaemonConfig& /*config*/, const std::string& config_path) {
  std::fprintf(stderr, "rimud: %s: live operation is being built (issue 4); use --replay for now\n",
               config_path.c_str());
  return 69;
}

}  // namespace rimu
