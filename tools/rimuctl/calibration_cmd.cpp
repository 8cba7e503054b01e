// rimuctl calibration show|reset [--state DIR]: the learned installation constants.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "config/calibration_file.hpp"
#include "config/daemon_config.hpp"
#include "core/units.hpp"
#include "daemon/calibration_store.hpp"
#include "daemon/exit_status.hpp"
#include "tools/cli/number_option.hpp"
#include "tools/rimuctl/commands.hpp"

namespace rimu::ctl {
namespace {

struct CalibrationOptions {
  std::string action;  // show | reset
  std::string dir;     // --state; empty: $STATE_DIRECTORY, else /var/lib/rimu/rimud
  int magnets = 4;
};

int reset(const std::string& path) {
  if (std::remove(path.c_str()) != 0) {
    if (errno == ENOENT) {
      std::printf("%s: nothing saved\n", path.c_str());
      return EX_OK;
    }
    std::fprintf(stderr, "rimuctl calibration: cannot delete %s: %s\n", path.c_str(), std::strerror(errno));
    return EXIT_FAILURE;
  }
  std::printf("%s: deleted; the next start learns the installation constants afresh\n", path.c_str());
  return EX_OK;
}

int show(const std::string& dir, const std::string& path, int magnets) {
  const config::CalibrationLoad l = config::load_calibration(dir, magnets);
  if (!l.present) {
    std::fprintf(stderr, "rimuctl calibration: %s: nothing saved yet\n", path.c_str());
    return EX_NOINPUT;
  }
  if (!l.calibration) {
    std::fprintf(stderr, "rimuctl calibration: %s\n", l.problem.c_str());
    return EXIT_FAILURE;
  }
  const InstallationCalibration& c = *l.calibration;
  std::printf("%s\n", path.c_str());
  std::printf("  magnets        %d, angles", c.magnets);
  for (int k = 0; k < c.magnets; ++k) std::printf(" %.3f", c.magnet_angles[static_cast<std::size_t>(k)] * rad_to_deg);
  std::printf(" deg (%d revolutions)\n", c.magnet_revs);
  std::printf("  axial scale    %+.1f ppm (%d revolutions)\n", c.axial_scale * 1e6, c.axial_scale_revs);
  std::printf("  gyro coupling  [%+.6f, %+.6f] = tilt %.4f deg (%d standing revolutions)\n", c.gyr_coupling.x(),
              c.gyr_coupling.y(), std::atan(c.gyr_coupling.norm()) * rad_to_deg, c.coupling_revs);
  if (c.g_sensitivity_s.maxCoeff() > 0.0)
    std::printf("  gyro g-sens.   %+.5f along gravity (%.0f s), %+.5f across it (%.0f s) deg/s/g\n",
                c.g_sensitivity.x() * rad_to_deg * standard_gravity, c.g_sensitivity_s.x(),
                c.g_sensitivity.y() * rad_to_deg * standard_gravity, c.g_sensitivity_s.y());
  if (c.axial_acc_s > 0.0)
    std::printf("  axial acc.     %+.3f mg against normal gravity (%.0f s standing)\n", c.axial_acc / standard_gravity * 1e3,
                c.axial_acc_s);
  if (c.in_plane_scale_s > 0.0)
    std::printf("  in-plane scale %+.1f ppm against normal gravity (%.0f s standing)\n", c.in_plane_scale * 1e6,
                c.in_plane_scale_s);
  std::printf("%s\n", config::calibration_to_json(c).dump(2).c_str());
  return EX_OK;
}

int run_calibration(const CalibrationOptions& o) {
  std::string dir = o.dir;
  if (dir.empty()) dir = resolve_state_directory(config::StateOptions{});
  if (dir.empty()) dir = "/var/lib/rimu/rimud";  // rimud.service's
  const std::string path = dir + "/" + config::calibration_file_name;
  return o.action == "reset" ? reset(path) : show(dir, path, o.magnets);
}

}  // namespace

Command add_calibration(CLI::App& app) {
  auto* sub = app.add_subcommand("calibration", "the saved installation constants (calibration.json)");
  sub->footer("show prints DIR/calibration.json, validated (exit 66 when nothing is saved); reset deletes\n"
              "it, so that the next start learns afresh. DIR: default $STATE_DIRECTORY, else\n"
              "/var/lib/rimu/rimud, rimud.service's (rimud@NAME: /var/lib/rimu/NAME).");
  auto o = std::make_shared<CalibrationOptions>();
  sub->add_option("ACTION", o->action, "show: print the constants; reset: delete them")
      ->required()
      ->check(CLI::IsMember({"show", "reset"}));
  sub->add_option("--state", o->dir, "the state directory that holds calibration.json")->type_name("DIR");
  cli::add_integer(*sub, "--magnets", o->magnets, 2, 16, "magnets per revolution the file must match (default 4)");
  return {sub, [o] { return run_calibration(*o); }};
}

}  // namespace rimu::ctl
