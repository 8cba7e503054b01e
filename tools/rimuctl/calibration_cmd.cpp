// rimuctl calibration show|reset [--state DIR]: the learned installation constants.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numbers>
#include <string>

#include "config/calibration_file.hpp"
#include "config/daemon_config.hpp"
#include "daemon/calibration_store.hpp"
#include "tools/rimuctl/commands.hpp"

namespace rimu::ctl {
namespace {

int usage(const char* why) {
  if (why) std::fprintf(stderr, "rimuctl calibration: %s\n", why);
  std::fprintf(why ? stderr : stdout,
               "usage: rimuctl calibration show|reset [--state DIR] [--magnets N]\n"
               "  show   print the saved installation constants (DIR/calibration.json), validated\n"
               "  reset  delete them: the next start learns afresh\n"
               "  DIR    default: $STATE_DIRECTORY, else /var/lib/rimu (rimud@NAME: /var/lib/rimu/NAME)\n");
  return why ? 64 : 0;
}

}  // namespace

int run_calibration(const Args& args) {
  std::string action, dir;
  int magnets = 4;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") return usage(nullptr);
    if (a == "--state") {
      if (i + 1 >= args.size()) return usage("--state needs a directory");
      dir = args[++i];
    } else if (a == "--magnets") {
      if (i + 1 >= args.size()) return usage("--magnets needs a number");
      char* end = nullptr;
      const long m = std::strtol(args[++i].c_str(), &end, 10);
      if (!end || *end || m < 2 || m > 16) return usage("--magnets: expected 2..16");
      magnets = static_cast<int>(m);
    } else if (action.empty() && (a == "show" || a == "reset")) {
      action = a;
    } else {
      return usage(("unknown argument '" + a + "'").c_str());
    }
  }
  if (action.empty()) return usage("show or reset?");
  if (dir.empty()) dir = resolve_state_directory(config::StateOptions{});
  if (dir.empty()) dir = "/var/lib/rimu";
  const std::string path = dir + "/" + config::calibration_file_name;
  if (action == "reset") {
    if (std::remove(path.c_str()) != 0) {
      if (errno == ENOENT) {
        std::printf("%s: nothing saved\n", path.c_str());
        return 0;
      }
      std::fprintf(stderr, "rimuctl calibration: cannot delete %s: %s\n", path.c_str(), std::strerror(errno));
      return 1;
    }
    std::printf("%s: deleted; the next start learns the installation constants afresh\n", path.c_str());
    return 0;
  }
  const config::CalibrationLoad l = config::load_calibration(dir, magnets);
  if (!l.present) {
    std::fprintf(stderr, "rimuctl calibration: %s: nothing saved yet\n", path.c_str());
    return 66;
  }
  if (!l.calibration) {
    std::fprintf(stderr, "rimuctl calibration: %s\n", l.problem.c_str());
    return 1;
  }
  const InstallationCalibration& c = *l.calibration;
  constexpr double deg = 180.0 / std::numbers::pi;
  std::printf("%s\n", path.c_str());
  std::printf("  magnets        %d, angles", c.magnets);
  for (int k = 0; k < c.magnets; ++k) std::printf(" %.3f", c.magnet_angles[static_cast<std::size_t>(k)] * deg);
  std::printf(" deg (%d revolutions)\n", c.magnet_revs);
  std::printf("  axial scale    %+.1f ppm (%d revolutions)\n", c.axial_scale * 1e6, c.axial_scale_revs);
  std::printf("  gyro coupling  [%+.6f, %+.6f] = tilt %.4f deg (%d standing revolutions)\n", c.gyr_coupling.x(),
              c.gyr_coupling.y(), std::atan(c.gyr_coupling.norm()) * deg, c.coupling_revs);
  std::printf("%s\n", config::calibration_to_json(c).dump(2).c_str());
  return 0;
}

}  // namespace rimu::ctl
