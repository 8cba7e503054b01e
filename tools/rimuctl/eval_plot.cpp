#include "tools/rimuctl/eval_plot.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include "core/units.hpp"

extern char** environ;

namespace rimu::ctl {
namespace {

namespace fs = std::filesystem;

constexpr const char* python = "/usr/bin/python3";  // Debian's, with python3-matplotlib
constexpr int script_no_matplotlib = 3;              // plot_eval.py's exit status without it

bool write_curve(const fs::path& path, const std::vector<eval::CurvePoint>& c) {
  std::ofstream f(path);
  if (!f) return false;
  f.precision(10);
  for (const eval::CurvePoint& p : c) {
    f << p.tau;
    for (const Eigen::Vector3d* v : {&p.eps, &p.dv, &p.ds})
      for (int k = 0; k < 3; ++k) f << ',' << (*v)[k] * (v == &p.eps ? rad_to_deg : 1.0);
    f << '\n';
  }
  return static_cast<bool>(f);
}

/// Runs argv[0] with argv (no shell) and waits: "" when it exited 0, else what went wrong.
std::string run_script(std::vector<std::string> args) {
  std::vector<char*> argv;
  for (std::string& s : args) argv.push_back(s.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = ::posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ);
  if (rc != 0) {
    return std::string("cannot run ") + python + ": " + std::strerror(rc) +
           (rc == ENOENT ? " (apt install python3 python3-matplotlib; scripts/deps.sh)" : "");
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return std::string("waitpid: ") + std::strerror(errno);
  }
  if (WIFSIGNALED(status)) return args[1] + " was killed by signal " + std::to_string(WTERMSIG(status));
  if (!WIFEXITED(status)) return args[1] + " did not exit";
  const int code = WEXITSTATUS(status);
  if (code == 0) return {};
  if (code == script_no_matplotlib) return "python3-matplotlib is not installed (apt install python3-matplotlib; scripts/deps.sh)";
  return args[1] + " failed with exit status " + std::to_string(code) + " (its message is above)";
}

}  // namespace

fs::path plot_script_path(const char* env_override, const fs::path& exe) {
  if (env_override != nullptr && *env_override != '\0') return env_override;
  // RIMU_DATA_FROM_BIN: the data directory relative to the programs' (../share/rimu for
  // an install; the build tree keeps a copy at the same place beside its bin/).
  return exe.parent_path() / RIMU_DATA_FROM_BIN / "plot_eval.py";
}

bool write_eval_plot(const std::string& png, const PlotSeries& run,
                     const std::optional<PlotSeries>& baseline, const eval::NoiseFloor& floor_at_T,
                     std::string& error) {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const fs::path script = plot_script_path(std::getenv("RIMU_PLOT_SCRIPT"), ec ? fs::path() : exe);
  if (!fs::is_regular_file(script, ec)) {
    error = "the plot script " + script.string() + " is missing (RIMU_PLOT_SCRIPT names another)";
    return false;
  }
  const fs::path dir = fs::temp_directory_path(ec) / ("rimuctl-plot-" + std::to_string(::getpid()));
  fs::create_directories(dir, ec);
  if (ec) {
    error = "cannot create " + dir.string() + ": " + ec.message();
    return false;
  }
  if (!write_curve(dir / "run.csv", run.curve) ||
      (baseline && !write_curve(dir / "base.csv", baseline->curve))) {
    error = "cannot write curve data under " + dir.string();
    fs::remove_all(dir, ec);
    return false;
  }
  const double T = run.curve.empty() ? 300.0 : run.curve.back().tau;
  std::vector<std::string> args = {python, script.string(), png,
                                   std::to_string(deg_from_rad(floor_at_T.eps)),
                                   std::to_string(floor_at_T.dv), std::to_string(floor_at_T.ds),
                                   std::to_string(T), "run=" + (dir / "run.csv").string()};
  if (baseline) args.push_back("baseline=" + (dir / "base.csv").string());
  error = run_script(std::move(args));
  fs::remove_all(dir, ec);
  return error.empty();
}

}  // namespace rimu::ctl
