#!/usr/bin/python3
"""The plot of `rimuctl eval --plot`: ε, ΔV and ΔS against time for a run (and its baseline).

rimuctl runs it with Debian's /usr/bin/python3 (python3-matplotlib) as
  plot_eval.py OUT.png FLOOR_EPS_DEG FLOOR_DV FLOOR_DS T LABEL=CURVE.csv [LABEL=CURVE.csv]
where each CSV row is  tau, eps x y z [deg], dV x y z [m/s], dS x y z [m]  and the floors are
the white-noise floor of Eq. (3) at T. Exit 3: matplotlib is not installed; 2: bad arguments.
"""
import csv
import sys

try:
    import matplotlib
except ImportError:
    sys.stderr.write("plot_eval.py: matplotlib is not installed (apt install python3-matplotlib)\n")
    sys.exit(3)
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402 (after choosing the backend)

if len(sys.argv) < 7:
    sys.stderr.write(__doc__)
    sys.exit(2)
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
