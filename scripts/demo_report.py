#!/usr/bin/env python3
"""What scripts/demo.sh prints after its live run (run with Debian's /usr/bin/python3).

  demo_report.py drive OUT TMP    the drive (--drive): detector against the truth, errors
  demo_report.py live OUT SPEED   the standing demo: messages, convergence, latency

OUT is the demo's output directory (live.jsonl, live.truth.jsonl, …), TMP its scratch one.
"""
import bisect
import json
import math
import sys


def lines(path):
    """The JSON objects of a JSON-lines file, one per non-empty line."""
    with open(path) as f:
        for line in f:
            line = line.strip()
            if line:
                yield json.loads(line)


def drive(out, tmp):


    hdr, truth_changes, prev = None, [], None
    for m in lines(f"{out}/live.truth.jsonl"):
        if m.get("type") == "header":
            hdr = m
        elif m.get("type") == "sample" and "standing" in m:
            if m["standing"] != prev:
                truth_changes.append((m["t"], "standing" if m["standing"] else "moving"))
                prev = m["standing"]
    t0 = hdr["t0"] if hdr else truth_changes[0][0]
    msgs = list(lines(f"{out}/live.jsonl"))
    imu = [m for m in msgs if m.get("type") == "imu"]
    seqs = [m["seq"] for m in imu]
    gaps = sum(b - a - 1 for a, b in zip(seqs, seqs[1:]) if b > a + 1)
    det = [(m["t"], m["event"][len("vehicle_"):]) for m in msgs
           if m.get("type") == "event" and m.get("event") in ("vehicle_moving", "vehicle_standing")]
    print(f"\nreceived from rimud: {len(imu)} imu ({gaps} missing by seq), "
          f"{sum(1 for m in msgs if m.get('type') == 'event')} events")
    print("\nthe vehicle: truth (rimu-sim) and rimud's detector (vehicle_moving / vehicle_standing), t since start [s]")
    print(f"{'truth':>24s}   {'rimud':>24s}")
    for k in range(max(len(truth_changes), len(det))):
        a = f"{truth_changes[k][0] - t0:8.1f}  {truth_changes[k][1]:9s}" if k < len(truth_changes) else ""
        b = f"{det[k][0] - t0:8.1f}  {det[k][1]:9s}" if k < len(det) else ""
        print(f"{a:>24s}   {b:>24s}")

    ev = json.load(open(f"{out}/live.eval.json"))
    fl = ev["floor"]["eps_deg"]
    # The still platform's raw error over the same window: ∫(RateOfTurn − truth ω) dt.
    raw = [m["fields"]["RateOfTurn"] for m in lines(f"{tmp}/static.decode.jsonl") if m.get("name") == "MTData2"]
    sts = [(m["t"], m["w"]) for m in lines(f"{tmp}/static.truth.jsonl") if m.get("type") == "sample"]
    ts, cum = [], [[0.0] * 3]
    for i, (t, w) in enumerate(sts):
        ts.append(t)
        if i:
            h = t - sts[i - 1][0]
            cum.append([cum[-1][k] + 0.5 * h * (raw[i][k] - w[k] + raw[i - 1][k] - sts[i - 1][1][k]) for k in range(3)])

    def at(x, k):
        i = min(max(bisect.bisect_left(ts, x), 1), len(ts) - 1)
        f = (x - ts[i - 1]) / (ts[i] - ts[i - 1])
        return cum[i - 1][k] + f * (cum[i][k] - cum[i - 1][k])

    still = [math.degrees(at(ev["to"], k) - at(ev["from"], k)) * ev["T"] / (ev["to"] - ev["from"]) for k in range(3)]
    print(f"\nthe driving window: {ev['to'] - ev['from']:.0f} s from t = {ev['from'] - t0:.1f} s "
          f"(10 s after the vehicle first moves at {ev['vehicle_first_moving'] - t0:.1f} s; it moves "
          f"{ev.get('window_truth_moving_s', 0):.0f} s of it), Eq. (3) at T = {ev['T']:.0f} s")
    print(f"{'axis':4s} {'eps [deg]':>10s} {'noise [deg]':>12s} {'beyond/floor':>13s} {'dV [m/s]':>10s} "
          f"{'acc [mg]':>9s} {'still eps [deg]':>16s}")
    for k, a in enumerate("xyz"):
        x = ev["axes"][a]
        print(f"{a:4s} {x['eps_deg']:10.4f} {x.get('eps_noise_deg', 0):12.4f} {x.get('eps_excess_over_floor', 0):13.2f} "
              f"{x['dv_m_s']:10.3f} {x['acc_err_mg']:9.4f} {still[k]:16.4f}")
    print(f"white-noise floor {fl:.4f}°; in-plane acc error {ev['acc_inplane_mg']:.4f} mg (rms of X, Y); "
          f"|ε_Z| / platform still = {abs(ev['axes']['z']['eps_deg']) / abs(still[2]):.3f}")
    d = ev.get("detector")
    if d:
        for span in ("window", "run"):
            x = d[span]
            print(f"standstill detector, {span}: truth stands {x['truth_standing_s']:.1f} s, moves {x['truth_moving_s']:.1f} s; "
                  f"missed standstill {x['missed_standstill_s']:.2f} s ({x['missed_standstill_n']}), "
                  f"false standstill {x['false_standstill_s']:.2f} s ({x['false_standstill_n']})")
    else:
        print("standstill detector: rimud published no vehicle_moving / vehicle_standing events")


def live(out, speed):


    msgs = list(lines(f"{out}/live.jsonl"))
    imu = [m for m in msgs if m.get("type") == "imu"]
    status = [m for m in msgs if m.get("type") == "status"]
    events = [m for m in msgs if m.get("type") == "event"]
    seqs = [m["seq"] for m in imu]
    gaps = sum(b - a - 1 for a, b in zip(seqs, seqs[1:]) if b > a + 1)
    print(f"\nreceived from rimud: {len(imu)} imu ({gaps} missing by seq), {len(status)} status, "
          f"{len(events)} events: " + " → ".join(e["event"] for e in events))

    # Convergence of the bias estimates. rimud's "bias" is the constant part of the in-plane
    # (x, y) signals in the sensor frame: the sensor's turn-on bias (+ its Gauss–Markov drift,
    # ≈ 10 °/h, 0.03 mg) plus what the mounting puts there on a vertical axis: the 0.25° tilt
    # couples the platform rate (ω sin tilt) and gravity (g sin tilt) into x/y, and the 4 mm
    # lever arm adds the centripetal −ω² r. "expected" is that sum, from the truth's header.
    hdr = next(lines(f"{out}/live.truth.jsonl"))
    cfg = hdr["config"]
    plat, sensor = cfg["platform"], cfg["sensor"]
    tilt, az = math.radians(plat["mount_tilt_deg"]), math.radians(plat.get("mount_tilt_azimuth_deg", 0.0))
    w = math.radians(plat["rate_dps"])
    axis = [math.sin(tilt) * math.cos(az), math.sin(tilt) * math.sin(az)]
    lever = plat.get("lever_arm_m", [0, 0, 0])
    deg_h, mg = 180 / math.pi * 3600, 1000 / 9.80665
    exp_gyr = [sensor["gyro"]["turn_on_bias_dps"][k] * 3600 + w * axis[k] * deg_h for k in range(2)]
    exp_acc = [sensor["acc"]["turn_on_bias_mg"][k] + (9.80665 * axis[k] - w * w * lever[k]) * mg for k in range(2)]
    print("\nbias estimates (sensor frame) as rimud published them, against what the simulator put there")
    print(f"{'t [s]':>7s}  {'state':9s} {'gyr x':>8s} {'gyr y':>8s} [°/h]  {'acc x':>6s} {'acc y':>6s} [mg]")
    marks, shown = [35, 40, 60, 90, 120, 180, 240, 300, 360], set()
    rotating = [s for s in status if s.get("state") == "rotating" and "gyr" in s.get("bias", {})]
    for s in status:
        t = s.get("t", 0) - hdr["t0"]
        due = [m for m in marks if t >= m and m not in shown]
        if not due and not (rotating and s is rotating[-1]):
            continue
        shown.update(m for m in marks if m <= t)
        b = s.get("bias", {})
        gyr = [f"{v * deg_h:+8.1f}" for v in b["gyr"]] if "gyr" in b else ["       -"] * 2
        acc = [f"{v * mg:+6.2f}" for v in b["acc"]] if "acc" in b else ["     -"] * 2
        print(f"{t:7.1f}  {s.get('state', '?'):9s} {gyr[0]} {gyr[1]}        {acc[0]} {acc[1]}")
        if rotating and s is rotating[-1]:
            break
    print(f"{'expected':>7s}  {'':9s} {exp_gyr[0]:+8.1f} {exp_gyr[1]:+8.1f}        {exp_acc[0]:+6.2f} {exp_acc[1]:+6.2f}"
          "   (turn-on bias + mount tilt and lever arm; ± the drift)")


def main(argv):
    if len(argv) != 4 or argv[1] not in ("drive", "live"):
        print(__doc__, file=sys.stderr)
        return 64
    (drive if argv[1] == "drive" else live)(argv[2], argv[3])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
