"""Prints the paper's Table 2 (T = 300 s) beside rimu's figures from three `rimuctl eval --json`
files: static, vertical axis, horizontal axis.

  /usr/bin/python3 scripts/table2.py STATIC.json VERTICAL.json HORIZONTAL.json [NOTE]
"""
import json
import sys

# The paper's Table 2: eps [deg], dV [m/s], dS [km], each for x, y, z.
PAPER = {"static": [16.35, -53.11, 5.62, 415.37, -332.5, 137.26, 41.46, -33.29, 6.67],
         "vertical": [-0.95, 0.9, 14.07, -33.66, 15.62, 95.76, -3.75, 4.2, 8.79],
         "horizontal": [1.08, 0.86, 9.2, 30.83, 32.96, 117.3, 3.3, 6.08, 23.16]}


def main(argv):
    if len(argv) not in (4, 5):
        sys.exit(__doc__)
    ours = {case: json.load(open(path)) for case, path in zip(PAPER, argv[1:4])}
    note = f";\n{argv[4]}" if len(argv) == 5 else ""
    print(f"\nTable 2 at T = 300 s: the paper's figures | rimu on the simulator (increment mode, seed 1){note}")
    print(f"{'':10s}{'':3s}" + "".join(f"{c:>26s}" for c in PAPER))
    rows = [("eps [deg]", "eps_deg", 0), ("dV [m/s]", "dv_m_s", 3), ("dS [km]", "ds_km", 6)]
    for label, key, base in rows:
        for k, axis in enumerate("xyz"):
            cells = "".join(f"{PAPER[c][base + k]:>12.2f} | {ours[c]['axes'][axis][key]:>10.3f} "
                            for c in PAPER)
            print(f"{label:10s} {axis.upper()} {cells}")
    f = ours["vertical"]["floor"]
    print(f"\nwhite-noise floor: eps {f['eps_deg']:.3f} deg, dV {f['dv_m_s']:.2f} m/s, dS {f['ds_km']:.3f} km")


if __name__ == "__main__":
    main(sys.argv)
