#include "tools/rimuctl/eval_plot.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "core/units.hpp"

namespace rimu::ctl {
namespace {

// The plotting script, run by Debian's python3 (python3-matplotlib; scripts/deps.sh).
constexpr const char* plot_script = R"PY(
import csv, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

out, floor_eps, floor_dv, floor_ds, T = sys.argv[1], *map(float, sys.argv[2:6])
series = []
for arg in sys.argv[6:]:
    label, path = arg.split("=", 1)
    rows = list(csv.reader(open(path)))
    cols = list(zip(*[[float(v) for v in r] for r in rows])) if rows else [[]] * 10
    series.append((label, cols))

fig, axes = plt.subplots(1, 3, figsize=(15, 4.8))
titles = [("attitude error |ε| [deg]", 1, 1.0), ("velocity error |ΔV| [m/s]", 4, 1.0),
          ("position error |ΔS| [km]", 7, 1e-3)]
colors = ["tab:red", "tab:green", "tab:blue"]
styles = ["-", "--"]
for ax, (title, col, scale) in zip(axes, titles):
    for si, (label, cols) in enumerate(series):
        if not cols or not cols[0]:
            continue
        t = cols[0]
        for k, name in enumerate("XYZ"):
            v = [max(abs(x) * scale, 1e-12) for x in cols[col + k]]
            ax.plot(t, v, styles[si % 2], color=colors[k], lw=1.2, label=f"{name} {label}")
    # The white-noise floor grows as N·√t (ε), and as Eq. 3 with that Δω for ΔV and ΔS.
    tt = [T * (i + 1) / 200.0 for i in range(200)]
    f = [floor_eps * (x / T) ** 0.5 for x in tt] if col == 1 else \
        [floor_dv * (x / T) ** 1.5 for x in tt] if col == 4 else \
        [floor_ds * (x / T) ** 2.5 * scale for x in tt]
    ax.plot(tt, f, ":", color="black", lw=1.5, label="white-noise floor")
    ax.set_xscale("log"); ax.set_yscale("log")
    ax.set_xlabel("time since window start [s]"); ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
axes[0].legend(fontsize=7, loc="upper left")
fig.suptitle("Eq. (3) error growth")
fig.tight_layout()
fig.savefig(out, dpi=110)
)PY";

bool write_curve(const std::filesystem::path& path, const std::vector<eval::CurvePoint>& c) {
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

}  // namespace

bool write_eval_plot(const std::string& png, const PlotSeries& run,
                     const std::optional<PlotSeries>& baseline, const eval::NoiseFloor& floor_at_T,
                     std::string& error) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path dir = fs::temp_directory_path(ec) / ("rimuctl-plot-" + std::to_string(::getpid()));
  fs::create_directories(dir, ec);
  if (ec) {
    error = "cannot create " + dir.string() + ": " + ec.message();
    return false;
  }
  const fs::path script = dir / "plot.py";
  {
    std::ofstream s(script);
    s << plot_script;
  }
  if (!write_curve(dir / "run.csv", run.curve) ||
      (baseline && !write_curve(dir / "base.csv", baseline->curve))) {
    error = "cannot write curve data under " + dir.string();
    fs::remove_all(dir, ec);
    return false;
  }
  const double T = run.curve.empty() ? 300.0 : run.curve.back().tau;
  std::vector<std::string> argv_s = {"/usr/bin/python3", script.string(), png,
                                     std::to_string(deg_from_rad(floor_at_T.eps)),
                                     std::to_string(floor_at_T.dv), std::to_string(floor_at_T.ds),
                                     std::to_string(T), "run=" + (dir / "run.csv").string()};
  if (baseline) argv_s.push_back("baseline=" + (dir / "base.csv").string());
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (std::string& s : argv_s) argv.push_back(s.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    std::perror("rimuctl: cannot run /usr/bin/python3");
    ::_exit(127);
  }
  int status = 0;
  if (pid < 0 || ::waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    error = "/usr/bin/python3 with matplotlib failed (is python3-matplotlib installed? scripts/deps.sh)";
    fs::remove_all(dir, ec);
    return false;
  }
  fs::remove_all(dir, ec);
  return true;
}

}  // namespace rimu::ctl
