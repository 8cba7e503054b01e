#!/usr/bin/python3
"""The paper's experiments on the simulator, one command (issue 3 item 4).

Simulates the paper's three cases (static, RM about a vertical axis, RM about a
horizontal axis) at its rate (150 deg/s) and raw rates (40 Hz, 100 Hz) with its sensor
figures plus realistic imperfections, replays every stream through `rimud --replay` in
every output mode and P, evaluates with `rimuctl eval`, and writes a Table-2-style
comparison (the paper's figures beside ours) to docs/results.md with a plot.

The motion table (METHOD.md "On a moving vehicle"): the simulator's driving profiles
(gentle, drive, rough) with the platform axis vertical, lateral and longitudinal, standstills
of 150 s and 40 s (the 40 s ones also with the installation constants a previous run of the
same installation saved, `rimud --replay --state DIR`), evaluated over 300 s from 10 s
after the vehicle first moves. `--motion` runs only that part and replaces its section of
docs/results.md; `--no-motion` leaves it out.

The navigation yardstick (METHOD.md "The yardstick", issue 18): `rimuctl eval --nav` on the
`drive` profile with each platform axis, rimu in `continuous` and `increment`, the raw sensor
(the same drive with the platform never turning), the truth's own increments and the
white-noise floor. `--nav` runs only that part and replaces its section; `--no-nav` leaves it
out.

The sweep (issue 19 item 5): `--sweep N [--seed S]` runs N random draws (sensor and
installation from `rimu-sim --randomize`, standing or a driving profile, platform axis, 40 /
100 / 1000 Hz, `mean` / `point` / `increments`), scores each against issue 9's standing and
moving targets, the axial accelerometer target and the navigation yardstick's, and writes the
table to build/experiments/sweep.md and sweep.json (`--write-docs`: also its section of
docs/results.md). Exit 2 when a draw failed or a figure is missing; with `--assert-targets`
(or RIMU_SWEEP_ASSERT=1) exit 1 when a draw misses a target.

Run it through scripts/experiments.sh (builds Release first). Uses only the standard
library; the plot comes from `rimuctl eval --plot` (matplotlib).
"""
import argparse
import concurrent.futures as cf
import json
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

# Paper Table 2 (T = 300 s): eps [deg], dV [m/s], dS [km] for X, Y, Z.
PAPER = {
    "static":     {"eps": [16.35, -53.11, 5.62], "dv": [415.37, -332.5, 137.26], "ds": [41.46, -33.29, 6.67]},
    "vertical":   {"eps": [-0.95, 0.9, 14.07],   "dv": [-33.66, 15.62, 95.76],   "ds": [-3.75, 4.2, 8.79]},
    "horizontal": {"eps": [1.08, 0.86, 9.2],     "dv": [30.83, 32.96, 117.3],    "ds": [3.3, 6.08, 23.16]},
}
CASES = ["static", "vertical", "horizontal"]
RATES = [100, 40]
MODES = ["paper", "increment", "continuous"]
POINTS = [4, 2, 1]
LOCKED_S = 30.0
RAMP_S = 2.0
WINDOW_FROM = LOCKED_S + RAMP_S + 20.0   # 20 s after spin-up
T = 300.0
DURATION = WINDOW_FROM + T + 5.0



# `--terrain X`: the drives' road slopes scaled (vehicle.terrain; None: the profiles' own).
# 0 gives the level roads of the simulator before session 23, bit for bit.
TERRAIN = None


def terrain_sets():
    return [] if TERRAIN is None else ["--set", f"vehicle.terrain={TERRAIN}"]

def run(cmd, **kw):
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)
    if r.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} exited {r.returncode}: {r.stderr.strip()[:2000]}")
    return r.stdout


class Runner:
    def __init__(self, bindir, work):
        self.bindir = bindir
        self.work = work

    def exe(self, name):
        return os.path.join(self.bindir, name)

    def simulate(self, case, rate, seed, extra=()):
        tag = f"{case}-{rate}-{seed}" + (f"-x{abs(hash(extra)) % 10**8}" if extra else "")
        out = os.path.join(self.work, tag + ".bin")
        truth = os.path.join(self.work, tag + ".truth.jsonl")
        cmd = [self.exe("rimu-sim"), "--config", os.path.join(ROOT, "config", "examples", f"sim-{case}.json"),
               "--set", f"sensor.rate_hz={rate}", "--set", f"duration_s={DURATION}",
               "--seed", str(seed), "--out", out, "--truth", truth]
        if case == "static":
            cmd += ["--set", f"platform.locked_s={DURATION + 10}"]  # never spins up
        for e in extra:
            cmd += ["--set", e]
        run(cmd)
        return out, truth

    def replay(self, stream, mode, points, tag, case="vertical"):
        cfg = os.path.join(self.work, f"rm-{mode}-{points}-{case}.json")
        if not os.path.exists(cfg):
            with open(cfg, "w") as f:
                # The site's latitude is known (the simulator's): axial calibration keeps
                # the Earth's rate when the axis is vertical (METHOD.md item 7). The
                # horizontal case's axis points south (vehicle roll 90°, yaw 0): with that
                # azimuth the Earth's axial part (−9.6 °/h) is kept too.
                site = {"latitude_deg": 50.45}
                if case == "horizontal":
                    site["axis_azimuth_deg"] = 180.0
                json.dump({"rm": {"mode": mode, "points": points}, "site": site}, f)
        out = os.path.join(self.work, f"{tag}.{mode}{points}.jsonl")
        run([self.exe("rimud"), "--config", cfg, "--replay", stream, "--jsonl", out])
        return out

    def evaluate(self, jsonl, truth, baseline=None, plot=None, window_from=WINDOW_FROM):
        cmd = [self.exe("rimuctl"), "eval", "--jsonl", jsonl, "--truth", truth, "--at", str(T),
               "--from", str(window_from), "--json"]
        if baseline:
            cmd += ["--baseline", baseline]
        if plot:
            cmd += ["--plot", plot]
        return json.loads(run(cmd))


def last_status(jsonl):
    st = None
    with open(jsonl) as f:
        for line in f:
            if '"type":"status"' in line:
                st = json.loads(line)
    return st or {}


DEG = math.pi / 180.0


def _interp(ts, vs, x):
    import bisect
    i = bisect.bisect_left(ts, x)
    if i <= 0:
        return vs[0]
    if i >= len(ts):
        return vs[-1]
    w = (x - ts[i - 1]) / (ts[i] - ts[i - 1])
    return vs[i - 1] + w * (vs[i] - vs[i - 1])


def z_breakdown(truth, jsonl, ev):
    """The axial (Z) error of one run split with the simulator's truth [deg].

    With b, s the calibrated axial bias and scale error, b_true, s_eff the sensor's
    (s_eff includes the mount tilt's cos), Θ the platform angle over the eval window E,
    W the scale's revolution window (N turns):
      bias_est   = −(b − b_true)·T                 the locked bias estimate's error
      scale_est  = −(s − s_eff)·Θ                  the scale estimate's error, of which
        scale_noise = −∫_W n dt · Θ/(N·2π)         white noise in W
        scale_drift = −∫_W b_gm dt · Θ/(N·2π)      the bias drift in W
        scale_bias  = −(b_true − b)·|W| · Θ/(N·2π) the locked bias error (≈ −bias_est)
        scale_other = the rest of scale_est: W's angle measurement (closure centres,
                      integration), 0 when the control points mark their magnets exactly
      drift      = ∫_E b_gm dt                     the bias drift in the eval window
      noise      = ∫_E n dt                        the white noise in the eval window
      rest       = ε − all of the above
    """
    t, nw, nb, ang, wz, hdr = [], [], [], [], [], None
    with open(truth) as f:
        for line in f:
            if line.startswith('{"type":"sample"'):
                j = json.loads(line)
                t.append(j["t"]); nw.append(j["nw"][2]); nb.append(j["nb"][2])
                ang.append(j["angle"]); wz.append(j["w"][2])
            elif hdr is None and '"header"' in line[:40]:
                hdr = json.loads(line)
    st, cal, bias_event = {}, None, ""
    with open(jsonl) as f:
        for line in f:
            if '"type":"status"' in line:
                st = json.loads(line)
            elif cal is None and '"axial_calibrated"' in line:
                cal = json.loads(line)
            elif '"axial_bias_estimated"' in line:
                bias_event = json.loads(line).get("detail", "")
    if cal is None or not hdr:
        return None
    import re
    m = re.search(r"over ([0-9]+) revolutions from t=([0-9.eE+-]+) s to t=([0-9.eE+-]+) s", cal.get("detail", ""))
    if not m:
        return None
    nrev, w0, w1 = int(m.group(1)), float(m.group(2)), float(m.group(3))
    cfg = hdr["config"]
    g = cfg["sensor"]["gyro"]
    s_true = g["scale_error_ppm"][2] * 1e-6
    s_eff = (1 + s_true) * math.cos(cfg["platform"].get("mount_tilt_deg", 0.0) * DEG) - 1
    b_true = g["turn_on_bias_dps"][2] * DEG
    # The bias absorbs the Earth's axial rate unless it was kept (vertical axis, latitude).
    t_start = t[0]
    lock = [w for tt, w in zip(t, wz) if tt < t_start + LOCKED_S - 1.0]
    e_z = sum(lock) / len(lock)
    kept = "Earth's rate kept" in bias_event
    if not kept:
        b_true += (1 + s_true) * e_z
    b = st.get("bias", {}).get("axial_bias", 0.0)
    s = st.get("bias", {}).get("axial_scale", 0.0)
    a, bb = t_start + WINDOW_FROM, t_start + WINDOW_FROM + T
    theta = _interp(t, ang, bb) - _interp(t, ang, a)
    k = theta / (nrev * 2 * math.pi)
    r = {"bias_est": -(b - b_true) * T, "scale_est": -(s - s_eff) * theta,
         "scale_noise": -(_interp(t, nw, w1) - _interp(t, nw, w0)) * k,
         "scale_drift": -(_interp(t, nb, w1) - _interp(t, nb, w0)) * k,
         "scale_bias": -(b_true - b) * (w1 - w0) * k,
         "drift": _interp(t, nb, bb) - _interp(t, nb, a),
         "noise": _interp(t, nw, bb) - _interp(t, nw, a)}
    eps = ev["axes"]["z"]["eps_deg"] * DEG
    r["scale_other"] = r["scale_est"] - (r["scale_noise"] + r["scale_drift"] + r["scale_bias"])
    r["rest"] = eps - (r["bias_est"] + r["scale_est"] + r["drift"] + r["noise"])
    out = {key: v / DEG for key, v in r.items()}
    out.update({"eps": eps / DEG, "w0": w0 - t_start, "w1": w1 - t_start, "revs": nrev})
    return out


def one_seed(runner, case, rate, seed):
    """All modes and P for one simulated stream; returns {(mode, P): eval result}."""
    stream, truth = runner.simulate(case, rate, seed)
    tag = os.path.splitext(stream)[0]
    res = {}
    variants = [("increment", 4)] if case == "static" else [(m, p) for m in MODES for p in POINTS]
    for mode, p in variants:
        jl = runner.replay(stream, mode, p, tag, case)
        r = runner.evaluate(jl, truth)
        r["status"] = last_status(jl)
        if case != "static" and (mode, p) == ("increment", 4):
            r["zb"] = z_breakdown(truth, jl, r)
        res[(mode, p)] = r
        os.remove(jl)
    os.remove(stream)
    os.remove(truth)
    return res


# ---------------------------------------------------------------------------------------
# On a moving vehicle (METHOD.md "On a moving vehicle")

PROFILES = ["gentle", "drive", "rough"]
MOUNTINGS = ["vertical", "lateral", "longitudinal"]
STANDSTILLS = [150, 40]
AFTER_MOTION_S = 10.0
MOTION_MARGIN_S = 5.0
MOTION_BEGIN = "<!-- motion:begin (scripts/experiments.sh --motion rewrites this section) -->"
MOTION_END = "<!-- motion:end -->"
# The platform axis in the simulator's ENU at the start (vehicle yaw 0: x_V east, y_V
# north): lateral z_B = y_V (north, azimuth 0°), longitudinal z_B = x_V (east, 90°). The
# vertical axis needs only the latitude. While the vehicle turns the axis' Earth part
# changes (≤ 9.6 °/h), which the daemon cannot know.
AXIS_AZIMUTH = {"vertical": None, "lateral": 0.0, "longitudinal": 90.0}
# Targets (the issue): X/Y ε beyond the realised white noise ≤ 2× floor RMS and ≤ 3× every
# seed (rough: ≤ 5× every seed); in-plane acc ≤ 0.2 mg RMS, ≤ 0.4 mg every seed;
# |ε_Z| ≤ 0.5× the same sensor without rotation over the same window.
XY_RMS_MAX, XY_SEED_MAX, XY_ROUGH_MAX = 2.0, 3.0, 5.0
ACC_RMS_MAX, ACC_SEED_MAX = 0.2, 0.4
Z_RATIO_MAX = 0.5


def motion_duration(standstill):
    return LOCKED_S + RAMP_S + standstill + AFTER_MOTION_S + T + MOTION_MARGIN_S


def rimud_has_state(bindir):
    """Whether this rimud has `--replay --state DIR` (the lead is adding it)."""
    r = subprocess.run([os.path.join(bindir, "rimud"), "--help"], stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, text=True)
    return "--state" in r.stdout


class MotionRunner(Runner):
    def simulate_drive(self, profile, mounting, seed, standstill, static=False, tag=None, duration=None):
        """A driving run; static: the same sensor and drive with the platform never turning
        (rate 0: the vehicle's timing, which hangs on locked_s, stays the same)."""
        tag = tag or f"m-{profile}-{mounting}-{standstill}-{seed}" + ("-static" if static else "")
        out = os.path.join(self.work, tag + ".bin")
        truth = os.path.join(self.work, tag + ".truth.jsonl")
        cfg = "sim-drive.json" if mounting == "vertical" else f"sim-drive-{mounting}.json"
        cmd = [self.exe("rimu-sim"), "--config", os.path.join(ROOT, "config", "examples", cfg),
               "--set", f"duration_s={duration or motion_duration(standstill)}", "--set", f"vehicle.profile={profile}",
               "--set", f"vehicle.mounting={mounting}", "--set", f"vehicle.standstill_s={standstill}",
               "--seed", str(seed), "--out", out, "--truth", truth]
        if static:
            cmd += ["--set", "platform.rate_dps=0"]
        run(cmd + terrain_sets())
        return out, truth

    def replay_drive(self, stream, mounting, tag, state_dir=None):
        cfg = os.path.join(self.work, f"rm-drive-{mounting}.json")
        if not os.path.exists(cfg):
            site = {"latitude_deg": 50.45}
            if AXIS_AZIMUTH[mounting] is not None:
                site["axis_azimuth_deg"] = AXIS_AZIMUTH[mounting]
            with open(cfg + ".tmp", "w") as f:
                json.dump({"rm": {"mode": "increment", "points": 4}, "site": site}, f)
            os.replace(cfg + ".tmp", cfg)
        out = os.path.join(self.work, f"{tag}.jsonl")
        cmd = [self.exe("rimud"), "--config", cfg, "--replay", stream, "--jsonl", out]
        if state_dir:
            cmd += ["--state", state_dir]
        run(cmd)
        return out

    def evaluate_drive(self, jsonl, truth):
        return json.loads(run([self.exe("rimuctl"), "eval", "--jsonl", jsonl, "--truth", truth, "--at", str(T),
                               "--after-motion", str(AFTER_MOTION_S), "--json"]))


def raw_error(runner, stream, truth, a, b):
    """The raw sensor's error [deg] per axis over [a, b]: ∫(RateOfTurn − truth ω) dt, both
    trapezoid over the samples (rimuctl decode of the stream; the truth's samples are the
    stream's, one for one). For a stream whose platform never turns this is the paper's
    static case: the sensor as it is, no compensation. (rimud's pass-through is not used:
    on a vehicle that turns about the axis it takes the yaw for the platform turning.)"""
    dec = run([runner.exe("rimuctl"), "decode", stream])
    raw = []
    for line in dec.splitlines():
        if '"MTData2"' in line:
            raw.append(json.loads(line)["fields"]["RateOfTurn"])
    ts, w = [], []
    with open(truth) as f:
        for line in f:
            if line.startswith('{"type":"sample"'):
                j = json.loads(line)
                ts.append(j["t"])
                w.append(j["w"])
    if len(raw) != len(ts):
        raise RuntimeError(f"{stream}: {len(raw)} frames but {len(ts)} truth samples")
    cum = [[0.0, 0.0, 0.0]]
    for i in range(1, len(ts)):
        h = ts[i] - ts[i - 1]
        cum.append([cum[-1][k] + 0.5 * h * ((raw[i][k] - w[i][k]) + (raw[i - 1][k] - w[i - 1][k])) for k in range(3)])
    return [(_interp(ts, [c[k] for c in cum], b) - _interp(ts, [c[k] for c in cum], a)) / DEG for k in range(3)]


def motion_summary(ev, static_ev):
    """The figures of one run that the motion table needs."""
    floor = ev["floor"]["eps_deg"]
    ax = ev["axes"]
    xy = [abs(ax[a]["eps_excess_deg"]) / floor for a in "xy"]
    z, zs = abs(ax["z"]["eps_deg"]), abs(static_ev["axes"]["z"]["eps_deg"])
    det = ev.get("detector", {})
    return {"xy_excess": xy, "xy_eps": [ax[a]["eps_over_floor"] for a in "xy"],
            "acc": ev["acc_inplane_mg"], "acc_worst": ev["acc_inplane_worst_mg"],
            "z": z, "z_static": zs, "z_ratio": z / zs if zs > 0 else float("nan"),
            "z_drift": ax["z"].get("eps_drift_deg"), "z_beyond": ax["z"].get("eps_beyond_noise_and_drift_deg"),
            "moving_s": ev.get("window_truth_moving_s"),
            "det": det, "outputs": ev["outputs"]}


def motion_chain(runner, profile, mounting, seeds, with_state):
    """One installation (profile, mounting) over all seeds. Each seed: the 150 s and 40 s
    standstill runs, their static twins, and (with_state) the 40 s run again with the
    installation constants the previous seed's 150 s run saved (the first seed's from an
    extra run of seed 1000)."""
    res = {}

    def one(seed, standstill, state_in=None, state_out=None, label=None):
        stream, truth = runner.simulate_drive(profile, mounting, seed, standstill)
        tag = os.path.splitext(stream)[0]
        out = {}
        variants = [("plain", None, state_out)]
        if state_in is not None:
            variants.append(("state", state_in, None))
        for name, sdir_in, sdir_out in variants:
            sdir = None
            if sdir_in is not None:
                sdir = tempfile.mkdtemp(dir=runner.work, prefix="state-in-")
                import shutil
                shutil.copy(os.path.join(sdir_in, "calibration.json"), sdir)
            elif sdir_out is not None:
                sdir = sdir_out
            jl = runner.replay_drive(stream, mounting, f"{tag}.{name}", state_dir=sdir)
            out[name] = (runner.evaluate_drive(jl, truth), last_status(jl))
            os.remove(jl)
        os.remove(stream)
        os.remove(truth)
        return out

    def static(seed, standstill, window):
        stream, truth = runner.simulate_drive(profile, mounting, seed, standstill, static=True)
        z = raw_error(runner, stream, truth, window[0], window[1])
        for f in (stream, truth):
            os.remove(f)
        return {"axes": {"z": {"eps_deg": z[2] * (T / (window[1] - window[0]))}}}

    prev_state = None
    if with_state:
        prev_state = tempfile.mkdtemp(dir=runner.work, prefix="state-")
        one(1000, 150, state_out=prev_state)
        if not os.path.exists(os.path.join(prev_state, "calibration.json")):
            raise RuntimeError(f"rimud --state {prev_state} wrote no calibration.json")
    for seed in seeds:
        state = tempfile.mkdtemp(dir=runner.work, prefix="state-") if with_state else None
        r150 = one(seed, 150, state_out=state)
        s150 = static(seed, 150, (r150["plain"][0]["from"], r150["plain"][0]["to"]))
        r40 = one(seed, 40, state_in=prev_state)
        s40 = static(seed, 40, (r40["plain"][0]["from"], r40["plain"][0]["to"]))
        res[(seed, 150, "plain")] = (motion_summary(r150["plain"][0], s150), r150["plain"][1])
        res[(seed, 40, "plain")] = (motion_summary(r40["plain"][0], s40), r40["plain"][1])
        if "state" in r40:
            res[(seed, 40, "state")] = (motion_summary(r40["state"][0], s40), r40["state"][1])
        if with_state and not os.path.exists(os.path.join(state, "calibration.json")):
            raise RuntimeError(f"rimud --state {state} wrote no calibration.json")
        prev_state = state
    return res


def motion_section(bindir, seeds, jobs):
    """Runs the motion experiments; returns the Markdown lines of their section."""
    import time
    t_start = time.monotonic()
    work = tempfile.mkdtemp(prefix="rimu-motion-")
    runner = MotionRunner(bindir, work)
    with_state = rimud_has_state(bindir)
    chains = [(p, m) for p in PROFILES for m in MOUNTINGS]
    results = {}
    with cf.ThreadPoolExecutor(max_workers=max(1, min(2, jobs))) as pool:
        futs = {pool.submit(motion_chain, runner, p, m, seeds, with_state): (p, m) for (p, m) in chains}
        for i, fut in enumerate(cf.as_completed(futs)):
            key = futs[fut]
            results[key] = fut.result()
            print(f"[motion {i + 1}/{len(chains)}] {key[0]} {key[1]} ({time.monotonic() - t_start:.0f} s)",
                  file=sys.stderr)
    elapsed = time.monotonic() - t_start
    variants = [(150, "plain"), (40, "plain")] + ([(40, "state")] if with_state else [])

    lines = []
    P = lines.append
    P(MOTION_BEGIN)
    P("## On a moving vehicle (METHOD.md \"On a moving vehicle\")")
    P("")
    P(f"Produced by `scripts/experiments.sh --motion` ({len(seeds)} seeds, {elapsed / 60:.1f} min with "
      f"{min(2, jobs)} processes). rimu-sim drives the vehicle (`vehicle.profile` gentle, drive, rough; "
      "`vehicle.mounting` vertical, lateral, longitudinal; the imperfections of config/examples/sim-drive*.json: "
      "2 % ripple, 0.25° mount tilt, 4 mm lever arm, magnets off by up to 0.5°, 0.1 % axial gyro scale error, "
      "100 Hz): 30 s locked, 2 s spin-up, then the vehicle stands for the standstill and drives. rimud "
      "(`increment`, P = 4, site latitude, the axis azimuth at the start heading for the horizontal axes) "
      f"replays each stream; `rimuctl eval --after-motion {AFTER_MOTION_S:.0f} --at {T:.0f}`: Eq. (3) over "
      f"{T:.0f} s starting {AFTER_MOTION_S:.0f} s after the truth's first moving sample, each output "
      "against the truth's own integral over its interval.")
    P("")
    P("Columns: 'X/Y beyond noise' = |ε − the white noise the simulator realised in the window| / floor "
      "(`eps_excess_over_floor`), RMS over seeds and both axes, and the worst; 'in-plane acc' = the RMS over "
      "X and Y of the mean accelerometer error (`acc_inplane_mg`), RMS over seeds, and the worst single axis "
      "of any seed; 'Z / static' = |ε_Z| over |ε_Z| of the same seed and drive with the platform never "
      "turning (`platform.rate_dps=0`: the raw sensor, uncompensated as in the paper's static column, "
      "`rimuctl decode` of the stream against the truth), over the same window; detector = rimud's "
      "`vehicle_moving` / `vehicle_standing` against the truth's `standing`: 'missed standstill' = truth "
      "standing, detector moving; 'false standstill' = truth moving, detector standing; seconds summed "
      "over the seeds (number of intervals), in the window and over the whole run; 'drift draws' = of the seeds "
      "above 0.5×, those whose Z error beyond the window's white noise and the axial gyro's own bias drift "
      "since the standstill that last refreshed the axial bias (`eps_beyond_noise_and_drift_deg`; the drift: "
      "the simulator's realised bias instability in the window against its mean over that standstill, "
      "what no estimate made at a standstill can know) is ≤ 0.5× static — the rule of the standing table's "
      "'drift draws'.")
    P("")
    if not with_state:
        P("*The 'saved constants' rows are missing: this rimud has no `--state` option (`rimud --help`).*")
        P("")
    P("| profile | axis | standstill | X/Y beyond noise rms/floor | worst/floor | in-plane acc rms [mg] | worst [mg] "
      "| Z/static rms | worst | seeds Z > 0.5× (drift draws) | window moving [s] | missed standstill window [s] (n) | false standstill window [s] (n) "
      "| missed standstill run [s] (n) | false standstill run [s] (n) |")
    P("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    verdicts = []
    for p in PROFILES:
        for m in MOUNTINGS:
            rr = results[(p, m)]
            for standstill, var in variants:
                runs = [rr[(s, standstill, var)][0] for s in seeds if (s, standstill, var) in rr]
                if not runs:
                    continue
                xy = [x for r in runs for x in r["xy_excess"]]
                acc = [r["acc"] for r in runs]
                acc_w = max(r["acc_worst"] for r in runs)
                zr = [r["z_ratio"] for r in runs]
                z_above = sum(1 for x in zr if x > Z_RATIO_MAX)
                z_draws = sum(1 for r in runs if r["z_ratio"] > Z_RATIO_MAX and r["z_beyond"] is not None and
                              abs(r["z_beyond"]) <= Z_RATIO_MAX * r["z_static"])
                mov = sum(r["moving_s"] or 0 for r in runs) / len(runs)

                def det(span, kind):
                    secs = sum(r["det"].get(span, {}).get(f"{kind}_standstill_s", 0.0) for r in runs)
                    n = sum(r["det"].get(span, {}).get(f"{kind}_standstill_n", 0) for r in runs)
                    have = any(span in r["det"] for r in runs)
                    return f"{secs:.1f} ({n})" if have else "–"

                label = f"{standstill} s" + (" + saved constants" if var == "state" else "")
                P(f"| {p} | {m} | {label} | {rms(xy):.2f} | {max(xy):.2f} | {rms(acc):.3f} | {acc_w:.3f} | "
                  f"{rms(zr):.3f} | {max(zr):.3f} | {z_above} ({z_draws}) | {mov:.0f} | {det('window', 'missed')} | "
                  f"{det('window', 'false')} | {det('run', 'missed')} | {det('run', 'false')} |")
                verdicts.append((p, m, label, rms(xy), max(xy), rms(acc), acc_w, max(zr), z_above, z_draws))
    P("")
    P("### Targets on a moving vehicle")
    P("")
    P(f"X/Y ε beyond the realised noise ≤ {XY_RMS_MAX:g}× floor RMS and ≤ {XY_SEED_MAX:g}× on every seed "
      f"(rough: ≤ {XY_ROUGH_MAX:g}× on every seed); in-plane acc ≤ {ACC_RMS_MAX:g} mg RMS and ≤ {ACC_SEED_MAX:g} mg "
      f"on every seed; |ε_Z| ≤ {Z_RATIO_MAX:g}× static on every seed (or a drift draw).")
    P("")
    P("| profile | axis | standstill | X/Y | in-plane acc | Z | all met |")
    P("|---|---|---|---|---|---|---|")
    met_all = 0
    for p, m, label, xy_rms, xy_max, acc_rms, acc_w, z_max, z_above, z_draws in verdicts:
        if p == "rough":
            ok_xy = xy_max <= XY_ROUGH_MAX
            xy_txt = f"worst {xy_max:.2f}× (≤ {XY_ROUGH_MAX:g})"
        else:
            ok_xy = xy_rms <= XY_RMS_MAX and xy_max <= XY_SEED_MAX
            xy_txt = f"rms {xy_rms:.2f}×, worst {xy_max:.2f}×"
        ok_acc = acc_rms <= ACC_RMS_MAX and acc_w <= ACC_SEED_MAX
        ok_z = z_above - z_draws == 0
        yn = lambda ok: "yes" if ok else "**no**"
        met_all += ok_xy and ok_acc and ok_z
        P(f"| {p} | {m} | {label} | {xy_txt}: {yn(ok_xy)} | rms {acc_rms:.3f}, worst {acc_w:.3f} mg: {yn(ok_acc)} | "
          f"worst {z_max:.3f}×, {z_above} seeds above" + (f" ({z_draws} drift draws)" if z_above else "") +
          f": {yn(ok_z)} | {yn(ok_xy and ok_acc and ok_z)} |")
    P("")
    P(f"{met_all} of {len(verdicts)} rows meet every target.")
    P("")
    P("The horizontal rows' X/Y beyond the realised noise (0.15–0.25× rms in session 15) carry the "
      "in-plane gyros' g-sensitivity estimate since session 16. These drives' sensor has no part of it that "
      "the rotation leaves (sim-drive*.json: the default diag(0.001, −0.001, 0.0005) °/s/g, whose s and a "
      "are 0), so the standstill's estimate is its noise, about 0.0003 °/s/g per term after 150 s, and the "
      "300 s window after it carries that as a level gyro's bias: about 0.9× the floor. On the sweep's "
      "sensors, drawn with the datasheet's spread, the estimate gains (docs/results.md \"The sweep\").")
    P("")
    P("Their in-plane acceleration carries the in-plane accelerometers' common scale estimate since session "
      "18. These sensors have no scale error (sim-drive*.json). After a 150 s standstill the lateral rows gain "
      "(0.019 → 0.012, 0.020 → 0.011, 0.023 → 0.015 mg rms for gentle, drive, rough): the estimate takes what "
      "else |f| = γ says is missing along gravity, as in Table 2's horizontal case. Where there is nothing to "
      "take, its own noise shows (0.015 mg after 60 s of standing, 0.02 mg after a 40 s standstill): the "
      "longitudinal rows rms +0.001 to +0.006 mg, the lateral 40 s rows −0.005 to +0.003 mg, worst 0.064 mg "
      "(gentle lateral 40 s with saved constants, was 0.037), all within the 0.4 mg target. On the sweep's "
      "sensors, drawn with the datasheet's scale spread, the axis along gravity gains 0.205 → 0.012 mg rms "
      "(docs/results.md \"The sweep, read\").")
    P("")
    P("Since session 20 a control point taken while the vehicle moves is its closure's centre in time along the"
      " platform's rate profile, not the gyro-angle midpoint that the body's own roll or pitch about the axis "
      "moves (docs/method-implementation.md \"Control points and tracking\"). The `rough` rows gained most: "
      "vertical worst X/Y 0.52× → 0.41× and 0.50× → 0.30× (150 s, 40 s), lateral 150 s in-plane acceleration "
      "rms 0.015 → 0.010 mg, worst 0.045 → 0.020 mg. The horizontal `rough` rows' X/Y moved both ways (worst "
      "2.12× → 2.16×, 1.43× → 1.60× lateral 40 s with saved constants, 2.00× → 2.12× and 1.92× → 1.85× "
      "longitudinal; rms by at most 0.04×), the other rows by at most 0.07× and 0.002 mg.")
    P("")
    P(MOTION_END)
    return lines



# ---------------------------------------------------------------------------------------
# The navigation yardstick (METHOD.md "The yardstick", issue 18): free-inertial strapdown
# from the truth's state along the drive, `rimuctl eval --nav`.

NAV_BEGIN = "<!-- nav:begin (scripts/experiments.sh --nav rewrites this section) -->"
NAV_END = "<!-- nav:end -->"
NAV_MOUNTINGS = ["vertical", "lateral", "longitudinal"]
NAV_MODES = ["continuous", "increment"]
NAV_WINDOW_S = 30
NAV_DURATION_S = 520  # sim-drive*.json: 30 s locked, 2 s spin-up, 150 s standing, 338 s driving
# Targets (issue 18): rimu's horizontal position drift ≤ 2× the white-noise floor's at 60 s
# and 120 s; heading error at 120 s ≤ 3× the floor's (RMS over windows and seeds).
NAV_POS_MAX, NAV_HEADING_MAX = 2.0, 3.0
# The aided yardstick (`rimuctl eval --nav --aided`): a GNSS/INS filter from the first moving
# sample, outages from 120 s of aided driving on, every NAV_WINDOW_S (4 per drive). Targets
# (issue 18, what the GNSS/INS judge asks): rimu ≤ the raw sensor at 60 s, ≤ 0.7× it at 120 s.
NAV_AIDED_FOR_S = 120
NAV_AIDED_MAX_60, NAV_AIDED_MAX_120 = 1.0, 0.7


def mount_matrix(tilt_deg, azimuth_deg):
    """T = C_S^B(θ = 0): the minimal rotation taking the axis n_S to z (platform_geometry)."""
    t, a = tilt_deg * DEG, azimuth_deg * DEG
    n = [math.sin(t) * math.cos(a), math.sin(t) * math.sin(a), math.cos(t)]
    k = [n[1], -n[0], 0.0]  # n × z
    s = math.sqrt(k[0] ** 2 + k[1] ** 2)
    if s < 1e-15:
        return [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
    k = [x / s for x in k]
    K = [[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]]
    K2 = [[sum(K[i][m] * K[m][j] for m in range(3)) for j in range(3)] for i in range(3)]
    return [[(1 if i == j else 0) + math.sin(t) * K[i][j] + (1 - math.cos(t)) * K2[i][j] for j in range(3)]
            for i in range(3)]


def raw_imu_jsonl(runner, stream, truth, out):
    """The raw sensor as imu lines: `rimuctl decode` of a stream whose platform never turns,
    its sensor frame turned into B by the known mount tilt T, the trapezoid of the samples
    over each sample interval (the truth's sample times, one for one). No bias removed."""
    dec = run([runner.exe("rimuctl"), "decode", stream])
    gyr, acc = [], []
    for line in dec.splitlines():
        if '"MTData2"' in line:
            fl = json.loads(line)["fields"]
            gyr.append(fl["RateOfTurn"])
            acc.append(fl["Acceleration"])
    ts, hdr = [], None
    with open(truth) as f:
        for line in f:
            if line.startswith('{"type":"sample"'):
                ts.append(json.loads(line)["t"])
            elif hdr is None and '"header"' in line[:40]:
                hdr = json.loads(line)
    if len(gyr) != len(ts):
        raise RuntimeError(f"{stream}: {len(gyr)} frames but {len(ts)} truth samples")
    p = hdr["config"]["platform"]
    T_ = mount_matrix(p.get("mount_tilt_deg", 0.0), p.get("mount_tilt_azimuth_deg", 0.0))
    rot = lambda v: [sum(T_[i][j] * v[j] for j in range(3)) for i in range(3)]
    g = [rot(x) for x in gyr]
    a = [rot(x) for x in acc]
    with open(out, "w") as f:
        for i in range(1, len(ts)):
            dt = ts[i] - ts[i - 1]
            dth = [0.5 * dt * (g[i - 1][k] + g[i][k]) for k in range(3)]
            dv = [0.5 * dt * (a[i - 1][k] + a[i][k]) for k in range(3)]
            f.write(json.dumps({"type": "imu", "t": ts[i], "dt": dt, "dth": dth, "dv": dv, "mode": "raw",
                                "rm": False}) + "\n")


def nav_one(runner, mounting, seed):
    """One seed of one mounting: rimu in each mode, the raw sensor, the truth and the floor."""
    tag = f"nav-{mounting}-{seed}"
    stream, truth = runner.simulate_drive("drive", mounting, seed, 150, tag=tag, duration=NAV_DURATION_S)
    raw_stream, raw_truth = runner.simulate_drive("drive", mounting, seed, 150, static=True, tag=tag + "-raw",
                                                  duration=NAV_DURATION_S)
    res = {}

    def ev(jsonl, tr):
        """The free-inertial yardstick's figures, the aided one's under "aided"."""
        cmd = [runner.exe("rimuctl"), "eval", "--nav", "--truth", tr, "--jsonl", jsonl, "--window", str(NAV_WINDOW_S),
               "--json"]
        r = json.loads(run(cmd))
        r["aided"] = json.loads(run(cmd + ["--aided", "--aided-for", str(NAV_AIDED_FOR_S)]))
        return r

    for mode in NAV_MODES:
        cfg = os.path.join(runner.work, f"rm-nav-{mode}-{mounting}.json")
        site = {"latitude_deg": 50.45}
        if AXIS_AZIMUTH[mounting] is not None:
            site["axis_azimuth_deg"] = AXIS_AZIMUTH[mounting]
        with open(cfg + f".{seed}.tmp", "w") as f:
            json.dump({"rm": {"mode": mode, "points": 4}, "site": site}, f)
        os.replace(cfg + f".{seed}.tmp", cfg)
        jl = os.path.join(runner.work, f"{tag}.{mode}.jsonl")
        run([runner.exe("rimud"), "--config", cfg, "--replay", stream, "--jsonl", jl])
        res[mode] = ev(jl, truth)
        os.remove(jl)
    raw_jl = os.path.join(runner.work, f"{tag}.raw.jsonl")
    raw_imu_jsonl(runner, raw_stream, raw_truth, raw_jl)
    res["raw"] = ev(raw_jl, raw_truth)
    for f in (stream, truth, raw_stream, raw_truth, raw_jl):
        os.remove(f)
    return res


def aided_lines(pooled):
    """The aided yardstick's table and targets (`rimuctl eval --nav --aided`)."""
    lines = []
    P = lines.append
    P("### Through a GNSS/INS filter: outages (`rimuctl eval --nav --aided`)")
    P("")
    P("What the navigation-grade issue's judge does: a loosely coupled GNSS/INS filter (core/eval/gnss_ins: a "
      "21-state error-state EKF like KF-GINS — position, velocity, attitude, gyro and accelerometer bias and scale "
      "factor, each sensor error a Gauss–Markov process, T = 1 h; the MTi-1's white noise, turn-on σ 0.2 °/s and "
      "5 mg, instability 10 °/h and 0.1 mg, scale factors 1000 ppm) starts from the truth's state at the vehicle's "
      f"first moving sample and takes the truth's position plus 2 cm (5 cm up) of white noise every second. After "
      f"{NAV_AIDED_FOR_S} s of aided driving, and every {NAV_WINDOW_S} s after that (4 outages per drive), a copy "
      "goes on free-inertial with the sensor errors it estimated; its horizontal position and heading error after "
      "60 s and 120 s. Same drives, seeds and inputs as above; the same GNSS fixes for every input of a drive. "
      f"Target (issue 18): rimu ≤ the raw sensor at 60 s and ≤ {NAV_AIDED_MAX_120:g}× it at 120 s (RMS over the "
      "outages and seeds). 'Truth over `increment`'s intervals' is the filter on the exact truth summed over the "
      "`increment` outputs' 0.6 s intervals: what the interval costs this filter's two-sample mechanisation, the "
      "least an `increment` output can reach.")
    P("")
    P("| axis | input | outages | pos 60 s mean / rms / max [m] | pos 120 s mean / rms / max [m] | heading 60 s / 120 s "
      "rms [°] | pos rms ×raw 60 s, 120 s | pos rms ×(floor + axial instability) 60 s, 120 s |")
    P("|---|---|---|---|---|---|---|---|")
    rows = [("truth increments", "continuous", "truth"), ("white-noise floor", "continuous", "floor"),
            ("floor + axial bias instability", "continuous", "floor_axial"),
            ("raw sensor (`platform.rate_dps` 0)", "raw", "run"), ("rimu `continuous`", "continuous", "run"),
            ("rimu `increment`", "increment", "run"),
            ("truth over `increment`'s intervals", "increment", "truth_run_intervals")]
    verdicts = []
    for m in NAV_MOUNTINGS:
        raw = {h: pooled(m, "raw", "run", h, "pos_h_m", True) for h in ("60", "120")}
        fa = {h: pooled(m, "continuous", "floor_axial", h, "pos_h_m", True) for h in ("60", "120")}
        for label, ev, row in rows:
            p = {h: pooled(m, ev, row, h, "pos_h_m", True) for h in ("60", "120")}
            hd = {h: pooled(m, ev, row, h, "heading_deg", True) for h in ("60", "120")}
            if not p["60"] or not p["120"]:
                continue
            r = [p[h]["rms"] / raw[h]["rms"] for h in ("60", "120")]
            a = [p[h]["rms"] / fa[h]["rms"] for h in ("60", "120")]
            P(f"| {m} | {label} | {p['60']['n']} | "
              + " | ".join(f"{p[h]['mean']:.2f} / {p[h]['rms']:.2f} / {p[h]['max']:.2f}" for h in ("60", "120"))
              + f" | {hd['60']['rms']:.3f} / {hd['120']['rms']:.3f} | {r[0]:.2f}, {r[1]:.2f} | {a[0]:.2f}, {a[1]:.2f} |")
            if ev in NAV_MODES and row == "run":
                verdicts.append((m, ev, r[0], r[1]))
    P("")
    P("| axis | mode | pos 60 s ×raw (≤ 1) | pos 120 s ×raw (≤ 0.7) | met |")
    P("|---|---|---|---|---|")
    for m, mode, r60, r120 in verdicts:
        ok = r60 <= NAV_AIDED_MAX_60 and r120 <= NAV_AIDED_MAX_120
        P(f"| {m} | `{mode}` | {r60:.2f} | {r120:.2f} | {'yes' if ok else '**no**'} |")
    met = sum(1 for v in verdicts if v[2] <= NAV_AIDED_MAX_60 and v[3] <= NAV_AIDED_MAX_120)
    P("")
    P(f"{met} of {len(verdicts)} mode × axis rows meet the aided targets.")
    P("")
    return lines


def pool(stats):
    """Pools per-run {n, mean, rms, max} into one."""
    stats = [s for s in stats if s]
    n = sum(s["n"] for s in stats)
    if n == 0:
        return None
    return {"n": n, "mean": sum(s["n"] * s["mean"] for s in stats) / n,
            "rms": math.sqrt(sum(s["n"] * s["rms"] ** 2 for s in stats) / n), "max": max(s["max"] for s in stats)}


def nav_section(bindir, seeds, jobs):
    """Runs the navigation yardstick; returns the Markdown lines of its section."""
    import time
    t_start = time.monotonic()
    work = tempfile.mkdtemp(prefix="rimu-nav-")
    runner = MotionRunner(bindir, work)
    jobs_list = [(m, s) for m in NAV_MOUNTINGS for s in seeds]
    results = {}
    with cf.ThreadPoolExecutor(max_workers=max(1, min(2, jobs))) as pool_:
        futs = {pool_.submit(nav_one, runner, m, s): (m, s) for (m, s) in jobs_list}
        for i, fut in enumerate(cf.as_completed(futs)):
            results[futs[fut]] = fut.result()
            print(f"[nav {i + 1}/{len(jobs_list)}] {futs[fut][0]} seed {futs[fut][1]} "
                  f"({time.monotonic() - t_start:.0f} s)", file=sys.stderr)
    elapsed = time.monotonic() - t_start
    # Rows: (label, which eval, which row of it).
    inputs = [("truth increments (check)", "continuous", "truth"),
              ("white-noise floor", "continuous", "floor"),
              ("floor + axial bias instability", "continuous", "floor_axial"),
              ("raw sensor (`platform.rate_dps` 0)", "raw", "run"),
              ("rimu `continuous`", "continuous", "run"),
              ("rimu `increment`", "increment", "run"),
              ("truth over `increment`'s intervals", "increment", "truth_run_intervals")]

    def pooled(m, ev, row, h, q, aided=False):
        return pool([(results[(m, s)][ev]["aided"] if aided else results[(m, s)][ev])["rows"][row][h][q]
                     for s in seeds])

    lines = []
    P = lines.append
    P(NAV_BEGIN)
    P("## Navigation yardstick (METHOD.md \"The yardstick\", issue 18)")
    P("")
    P(f"Produced by `scripts/experiments.sh --nav` ({len(seeds)} seeds, {elapsed / 60:.1f} min with "
      f"{min(2, jobs)} processes). rimu-sim drives the `drive` profile (config/examples/sim-drive*.json: 30 s "
      "locked, 2 s spin-up, 150 s standing, then 338 s of driving at up to 20 m/s with turns of up to 15 °/s, "
      "road and 10–30 Hz vibration; 2 % ripple, 0.25° mount tilt, 4 mm lever arm, magnets off by up to 0.5°, "
      "0.1 % axial gyro scale error, 100 Hz) with the platform axis vertical, lateral and longitudinal. "
      f"`rimuctl eval --nav --window {NAV_WINDOW_S}`: a free-inertial strapdown mechanisation (WGS-84, Earth "
      "and transport rate, Coriolis, normal gravity; two-sample coning and sculling, core/eval/strapdown) starts "
      f"from the truth's position, velocity and attitude every {NAV_WINDOW_S} s from the vehicle's first moving "
      "sample and integrates the input's increments; the horizontal position, horizontal velocity and heading "
      "error after 60 s and 120 s, mean / RMS / max over the windows (8 per drive) and seeds.")
    P("")
    P("Inputs: 'truth increments' = the simulator's exact increments per sample (the yardstick's own check: "
      "frames, signs, gravity); 'white-noise floor' = the same plus white noise at the MTi-1's densities "
      "(0.007 °/s/√Hz, 120 µg/√Hz) at 100 Hz, 3 draws per seed; 'raw sensor' = the same seed's drive with the "
      "platform never turning, `rimuctl decode` of its stream turned into B by the known mount tilt, no bias "
      "removed; rimu = `rimud --replay` (P = 4, site latitude, the axis azimuth at the start for the horizontal "
      "axes) in each mode, `rm:false` outputs included; 'truth over `increment`'s intervals' = the truth's exact "
      "increments summed over the `increment` outputs' intervals (what a perfect sensor sending at those "
      "instants gives: the loss of 0.6 s increments themselves); 'floor + axial bias instability' = the floor's "
      "draws plus the gyro's Gauss–Markov bias on the platform axis as the simulator drew it (the truth's `nb`, "
      "B's z): the one sensor error a rotation about that axis does not modulate, and which no standstill can "
      "follow while the vehicle drives; with the white noise, the floor a single-axis rotation can reach.")
    P("")
    P("| axis | input | windows | pos 60 s mean / rms / max [m] | pos 120 s mean / rms / max [m] | vel 60 s / 120 s rms [m/s] "
      "| heading 60 s rms [°] | heading 120 s rms / max [°] | pos rms / floor 60 s, 120 s | heading rms / floor 120 s |")
    P("|---|---|---|---|---|---|---|---|---|---|")
    verdicts = []
    raw_r = (float("nan"),) * 3
    for m in NAV_MOUNTINGS:
        fl = {h: (pooled(m, "continuous", "floor", h, "pos_h_m"), pooled(m, "continuous", "floor", h, "heading_deg"))
              for h in ("60", "120")}
        fa = {h: (pooled(m, "continuous", "floor_axial", h, "pos_h_m"),
                  pooled(m, "continuous", "floor_axial", h, "heading_deg")) for h in ("60", "120")}
        for label, ev, row in inputs:
            p60, p120 = pooled(m, ev, row, "60", "pos_h_m"), pooled(m, ev, row, "120", "pos_h_m")
            v60, v120 = pooled(m, ev, row, "60", "vel_h_m_s"), pooled(m, ev, row, "120", "vel_h_m_s")
            h60, h120 = pooled(m, ev, row, "60", "heading_deg"), pooled(m, ev, row, "120", "heading_deg")
            if not p60:
                continue
            nd = 4 if row == "truth" else 2
            r60 = p60["rms"] / fl["60"][0]["rms"]
            r120 = p120["rms"] / fl["120"][0]["rms"] if p120 else float("nan")
            rh = h120["rms"] / fl["120"][1]["rms"] if h120 else float("nan")
            P(f"| {m} | {label} | {p60['n']} | {p60['mean']:.{nd}f} / {p60['rms']:.{nd}f} / {p60['max']:.{nd}f} | "
              + (f"{p120['mean']:.{nd}f} / {p120['rms']:.{nd}f} / {p120['max']:.{nd}f}" if p120 else "–") + " | "
              f"{v60['rms']:.4f} / {v120['rms'] if v120 else float('nan'):.4f} | {h60['rms']:.4f} | "
              + (f"{h120['rms']:.4f} / {h120['max']:.4f}" if h120 else "–") + f" | {r60:.2f}, {r120:.2f} | {rh:.2f} |")
            if ev == "raw":
                raw_r = (r60, r120, rh)
            if ev in NAV_MODES and row == "run":
                axial = (p60["rms"] / fa["60"][0]["rms"], p120["rms"] / fa["120"][0]["rms"],
                         h120["rms"] / fa["120"][1]["rms"])
                verdicts.append((m, ev, r60, r120, rh, raw_r, axial))
    P("")
    P("### Targets of the navigation yardstick (issue 18)")
    P("")
    P(f"rimu's horizontal position error ≤ {NAV_POS_MAX:g}× the white-noise floor's at 60 s and at 120 s, heading "
      f"error at 120 s ≤ {NAV_HEADING_MAX:g}× the floor's (RMS over windows and seeds); the raw sensor's ratios "
      "beside them, and rimu's against the floor with the axial bias instability (what a single-axis rotation "
      "can reach).")
    P("")
    P("| axis | mode | pos 60 s ×floor | pos 120 s ×floor | heading 120 s ×floor | raw: pos 60 s, 120 s, heading ×floor "
      "| ×(floor + axial instability): pos 60 s, 120 s, heading | met |")
    P("|---|---|---|---|---|---|---|---|")
    for m, mode, r60, r120, rh, raw, axial in verdicts:
        ok = r60 <= NAV_POS_MAX and r120 <= NAV_POS_MAX and rh <= NAV_HEADING_MAX
        P(f"| {m} | `{mode}` | {r60:.2f} | {r120:.2f} | {rh:.2f} | {raw[0]:.1f}, {raw[1]:.1f}, {raw[2]:.1f} | "
          f"{axial[0]:.2f}, {axial[1]:.2f}, {axial[2]:.2f} | {'yes' if ok else '**no**'} |")
    P("")
    # The reading, from the figures above (so that a rerun keeps it true).
    def worst(ev, row, h, q, stat):
        vals = [pooled(m, ev, row, h, q) for m in NAV_MOUNTINGS]
        return max(v[stat] for v in vals if v)
    met = sum(1 for v in verdicts if v[2] <= NAV_POS_MAX and v[3] <= NAV_POS_MAX and v[4] <= NAV_HEADING_MAX)
    P(f"Reading. The yardstick's own check: on the truth's exact increments the mechanisation stays within "
      f"{worst('continuous', 'truth', '60', 'pos_h_m', 'max') * 1000:.1f} mm after 60 s and "
      f"{worst('continuous', 'truth', '120', 'pos_h_m', 'max') * 1000:.1f} mm after 120 s (every window, seed and "
      f"axis; heading ≤ {worst('continuous', 'truth', '120', 'heading_deg', 'max'):.1e}°), so frames, signs, the "
      "Earth and transport rate, Coriolis and gravity agree between the simulator and the mechanisation; "
      "everything above it is the input's. The white-noise floor is what no compensation can beat. The raw "
      "sensor (its turn-on biases uncompensated) drifts "
      f"{min(v[5][0] for v in verdicts):.0f}–{max(v[5][0] for v in verdicts):.0f}× the floor after 60 s. "
      "`increment` outputs are 0.6 s apart: summing even the exact truth over their intervals costs "
      f"up to {max(pooled(m, 'increment', 'truth_run_intervals', '60', 'pos_h_m')['rms'] / pooled(m, 'continuous', 'floor', '60', 'pos_h_m')['rms'] for m in NAV_MOUNTINGS):.2f}× "
      "the floor after 60 s (the vehicle's turns and the road's 0.3–2 Hz pitch and roll inside an interval, which a "
      "two-sample mechanisation cannot see), the least any `increment` output can do here. "
      f"{met} of {len(verdicts)} mode × axis rows meet the issue's targets.")
    P("")
    lines += aided_lines(pooled)
    P(NAV_END)
    return lines


# ---------------------------------------------------------------------------------------
# The sweep (issue 19 item 5): N random draws of sensor and installation (rimu-sim
# --randomize), motion, axis, rate and sampling, each scored against issue 9's standing and
# moving targets, the axial accelerometer target and the navigation yardstick's.

SWEEP_BEGIN = "<!-- sweep:begin (scripts/experiments.sh --sweep N --write-docs rewrites this section) -->"
SWEEP_END = "<!-- sweep:end -->"
SWEEP_PROFILES = ["none"] + PROFILES
SWEEP_RATES = [40, 100, 1000]
SWEEP_SAMPLINGS = ["mean", "point", "increments"]
SWEEP_STANDSTILL_S = 150
SWEEP_WINDOW_FROM = WINDOW_FROM  # standing draws: the standing table's window
# Standing targets (issue 9 "Standing", the standing table's): X/Y beyond the realised noise
# ≤ 0.5× floor on every seed; in-plane acc ≤ 0.1 mg (vertical axis) / ≤ 0.5 mg (horizontal).
STANDING_XY_EXCESS_MAX = 0.5
STANDING_ACC_VERTICAL_MAX, STANDING_ACC_HORIZONTAL_MAX = 0.1, 0.5
# Issue 19 item 4: the vertical axis's axial accelerometer error ≤ 0.1 mg with the site known.
AXIAL_ACC_MAX = 0.1


def sweep_draw_params(seed, i):
    """Draw i of the sweep with seed: what it simulates (deterministic for (seed, i))."""
    import random
    rng = random.Random(f"rimu-sweep:{seed}:{i}")
    return {"draw": i, "profile": rng.choice(SWEEP_PROFILES), "mounting": rng.choice(MOUNTINGS),
            "rate": rng.choice(SWEEP_RATES), "sampling": rng.choice(SWEEP_SAMPLINGS),
            "randomize": rng.randrange(1, 2 ** 31), "seed": rng.randrange(1, 2 ** 31)}


class SweepRunner(MotionRunner):
    def __init__(self, bindir, work, t_eval, standstill):
        super().__init__(bindir, work)
        self.t_eval = t_eval
        self.standstill = standstill

    def moving_s(self):
        """How long a driving draw drives."""
        return AFTER_MOTION_S + self.t_eval + MOTION_MARGIN_S

    def nav_120(self):
        """Whether the drives are long enough for the yardstick's 120 s figures."""
        return self.moving_s() >= 125.0

    def aided_for(self):
        """The aided stretch before the first outage: NAV_AIDED_FOR_S, shorter on short drives
        (a 60 s outage must fit)."""
        return max(0.0, min(float(NAV_AIDED_FOR_S), self.moving_s() - 62.0))

    def aided_120(self):
        """Whether a 120 s outage fits after the aided stretch."""
        return self.moving_s() - self.aided_for() >= 121.0

    def duration(self, d):
        if d["profile"] == "none":
            return SWEEP_WINDOW_FROM + self.t_eval + MOTION_MARGIN_S
        return LOCKED_S + RAMP_S + self.standstill + AFTER_MOTION_S + self.t_eval + MOTION_MARGIN_S

    def sim_sets(self, d, static):
        """Further rimu-sim `--set`s of a draw (none; PlatformRateRunner: the platform's rate)."""
        return []

    def simulate_draw(self, d, static=False):
        tag = f"sw-{d['draw']}" + ("-static" if static else "")
        out = os.path.join(self.work, tag + ".bin")
        truth = os.path.join(self.work, tag + ".truth.jsonl")
        cfg = "sim-drive.json" if d["mounting"] == "vertical" else f"sim-drive-{d['mounting']}.json"
        rate = d["rate"]
        internal = rate * math.ceil(800 / rate)  # ≥ 800 Hz, a multiple of the rate
        sampling = "point" if d["sampling"] == "point" else "mean"
        cmd = [self.exe("rimu-sim"), "--config", os.path.join(ROOT, "config", "examples", cfg),
               "--randomize", str(d["randomize"]), "--seed", str(d["seed"]),
               "--set", f"duration_s={self.duration(d)}", "--set", f"sensor.rate_hz={rate}",
               "--set", f"sensor.sampling={sampling}", "--set", f"sensor.internal_rate_hz={internal}",
               "--set", f"vehicle.profile={d['profile']}", "--set", f"vehicle.mounting={d['mounting']}",
               "--set", f"vehicle.standstill_s={self.standstill}", "--out", out, "--truth", truth]
        cmd += self.sim_sets(d, static)
        if d["sampling"] == "increments" and not static:
            cmd += ["--set", 'output.items=["PacketCounter","SampleTimeFine","Acceleration","RateOfTurn",'
                             '"DeltaQ","DeltaV","StatusWord"]']
        if static:
            cmd += ["--set", "platform.rate_dps=0"]
        run(cmd + terrain_sets())
        return out, truth

    def replay_draw(self, d, stream, mode):
        site = {"latitude_deg": 50.45}
        if AXIS_AZIMUTH[d["mounting"]] is not None:
            site["axis_azimuth_deg"] = AXIS_AZIMUTH[d["mounting"]]
        doc = {"rm": {"mode": mode, "points": 4}, "site": site,
               "sensor": {"sampling": "point" if d["sampling"] == "point" else "mean"}}
        if d["sampling"] == "increments":
            doc["device"] = {"inertial": "increments"}
        cfg = os.path.join(self.work, f"sw-{d['draw']}.{mode}.rimud.json")
        with open(cfg, "w") as f:
            json.dump(doc, f)
        out = os.path.join(self.work, f"sw-{d['draw']}.{mode}.jsonl")
        run([self.exe("rimud"), "--config", cfg, "--replay", stream, "--jsonl", out])
        return out


def finite(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def sweep_one(runner, d):
    """One draw: simulate (and its static twin), replay, evaluate; its figures and verdicts."""
    import time
    t0 = time.monotonic()
    moving = d["profile"] != "none"
    stream, truth = runner.simulate_draw(d)
    with open(truth) as f:
        cfg = json.loads(f.readline())["config"]
    jl = runner.replay_draw(d, stream, "increment")
    cmd = [runner.exe("rimuctl"), "eval", "--jsonl", jl, "--truth", truth, "--at", str(runner.t_eval), "--json"]
    cmd += ["--after-motion", str(AFTER_MOTION_S)] if moving else ["--from", str(SWEEP_WINDOW_FROM)]
    ev = json.loads(run(cmd))
    st = last_status(jl)
    os.remove(jl)
    s_stream, s_truth = runner.simulate_draw(d, static=True)
    z_static = raw_error(runner, s_stream, s_truth, ev["from"], ev["to"])[2] * (runner.t_eval / (ev["to"] - ev["from"]))
    ax = ev["axes"]
    floor = ev["floor"]["eps_deg"]
    fig = {"xy_excess": max(abs(ax[a]["eps_excess_deg"]) / floor for a in "xy"),
           "acc_inplane_worst_mg": ev["acc_inplane_worst_mg"],
           "z_ratio": abs(ax["z"]["eps_deg"]) / abs(z_static) if z_static else float("nan"),
           "z_beyond_ratio": (abs(ax["z"]["eps_beyond_noise_and_drift_deg"]) / abs(z_static)
                              if z_static and ax["z"].get("eps_beyond_noise_and_drift_deg") is not None else None),
           "axial_acc_mg": abs(ax["z"]["acc_err_mg"]),
           "rm_quality": st.get("rm_quality"), "rm_quality_reason": st.get("rm_quality_reason")}
    if moving:
        njl = runner.replay_draw(d, stream, "continuous")
        # Errors that follow the motion: the spread of 2 s block errors of the per-sample
        # output while the vehicle moves, beyond the sensor's white noise and bias instability.
        blk = json.loads(run([runner.exe("rimuctl"), "eval", "--jsonl", njl, "--truth", truth, "--at",
                              str(runner.t_eval), "--after-motion", str(AFTER_MOTION_S), "--json"]))
        mv = blk.get("blocks", {}).get("moving", {})
        if mv.get("blocks"):
            fig["blk_gyro_xy_dph"] = max(mv["gyro_std_dph"][:2])
            fig["blk_gyro_z_dph"] = mv["gyro_std_dph"][2]
            fig["blk_acc_xy_mg"] = max(mv["acc_std_mg"][:2])
        nav_cmd = ["eval", "--nav", "--window", str(NAV_WINDOW_S), "--json"]
        nav = json.loads(run([runner.exe("rimuctl"), *nav_cmd, "--truth", truth, "--jsonl", njl]))
        aided_cmd = nav_cmd + ["--aided", "--aided-for", f"{runner.aided_for():g}"]
        aided = json.loads(run([runner.exe("rimuctl"), *aided_cmd, "--truth", truth, "--jsonl", njl]))
        os.remove(njl)
        # The raw sensor through the same filter: the static twin (same sensor, same drive).
        raw_jl = os.path.join(runner.work, f"sw-{d['draw']}.raw.jsonl")
        raw_imu_jsonl(runner, s_stream, s_truth, raw_jl)
        aided_raw = json.loads(run([runner.exe("rimuctl"), *aided_cmd, "--truth", s_truth, "--jsonl", raw_jl]))
        os.remove(raw_jl)

        def ratio(ev, h, q, floor="floor", over=None):
            try:
                den = (over or ev)["rows"]["run" if over else floor][h][q]["rms"]
                return ev["rows"]["run"][h][q]["rms"] / den
            except (KeyError, TypeError, ZeroDivisionError):
                return float("nan")
        fig["nav_pos60"], fig["nav_pos120"], fig["nav_heading120"] = (
            ratio(nav, "60", "pos_h_m"), ratio(nav, "120", "pos_h_m"), ratio(nav, "120", "heading_deg"))
        fig["nav_axial_pos60"], fig["nav_axial_pos120"], fig["nav_axial_heading120"] = (
            ratio(nav, "60", "pos_h_m", "floor_axial"), ratio(nav, "120", "pos_h_m", "floor_axial"),
            ratio(nav, "120", "heading_deg", "floor_axial"))
        fig["aided_pos60"], fig["aided_pos120"] = (ratio(aided, "60", "pos_h_m", over=aided_raw),
                                                   ratio(aided, "120", "pos_h_m", over=aided_raw))
        # What the raw sensor and rimu each leave beside the axis's own instability (sweep.json).
        fig["aided_axial_pos60"], fig["aided_axial_pos120"] = (ratio(aided, "60", "pos_h_m", "floor_axial"),
                                                               ratio(aided, "120", "pos_h_m", "floor_axial"))
        fig["aided_raw_axial_pos60"], fig["aided_raw_axial_pos120"] = (
            ratio(aided_raw, "60", "pos_h_m", "floor_axial"), ratio(aided_raw, "120", "pos_h_m", "floor_axial"))
    for f in (stream, truth, s_stream, s_truth):
        os.remove(f)
    # Verdicts: (target, figure, limit, met); only the targets that apply to this draw.
    v = []
    if moving:
        lim = XY_ROUGH_MAX if d["profile"] == "rough" else XY_SEED_MAX
        v.append(("xy", fig["xy_excess"], lim, fig["xy_excess"] <= lim))
        v.append(("acc", fig["acc_inplane_worst_mg"], ACC_SEED_MAX, fig["acc_inplane_worst_mg"] <= ACC_SEED_MAX))
    else:
        lim = STANDING_ACC_VERTICAL_MAX if d["mounting"] == "vertical" else STANDING_ACC_HORIZONTAL_MAX
        v.append(("xy", fig["xy_excess"], STANDING_XY_EXCESS_MAX, fig["xy_excess"] <= STANDING_XY_EXCESS_MAX))
        v.append(("acc", fig["acc_inplane_worst_mg"], lim, fig["acc_inplane_worst_mg"] <= lim))
    zb = fig["z_beyond_ratio"]
    v.append(("z", fig["z_ratio"], Z_RATIO_MAX, fig["z_ratio"] <= Z_RATIO_MAX or (zb is not None and zb <= Z_RATIO_MAX)))
    if d["mounting"] == "vertical":
        v.append(("axial_acc", fig["axial_acc_mg"], AXIAL_ACC_MAX, fig["axial_acc_mg"] <= AXIAL_ACC_MAX))
    if moving:
        v.append(("nav_pos60", fig["nav_pos60"], NAV_POS_MAX, fig["nav_pos60"] <= NAV_POS_MAX))
        if runner.nav_120():  # a drive long enough for 120 s windows
            v.append(("nav_pos120", fig["nav_pos120"], NAV_POS_MAX, fig["nav_pos120"] <= NAV_POS_MAX))
            v.append(("nav_heading120", fig["nav_heading120"], NAV_HEADING_MAX,
                      fig["nav_heading120"] <= NAV_HEADING_MAX))
        v.append(("aided_pos60", fig["aided_pos60"], NAV_AIDED_MAX_60, fig["aided_pos60"] <= NAV_AIDED_MAX_60))
        if runner.aided_120():
            v.append(("aided_pos120", fig["aided_pos120"], NAV_AIDED_MAX_120, fig["aided_pos120"] <= NAV_AIDED_MAX_120))
    imp = {"gyro": {k: cfg["sensor"]["gyro"][k] for k in ("turn_on_bias_dps", "scale_error_ppm", "non_orthogonality_mrad",
                                                           "case_misalignment_mrad", "scale_asymmetry_ppm",
                                                           "g_sensitivity_dps_per_g", "warmup_bias_dps")},
           "mount_tilt_deg": cfg["platform"]["mount_tilt_deg"], "lever_arm_m": cfg["platform"]["lever_arm_m"],
           "ripple": [h["amplitude"] for h in cfg["platform"]["ripple"]]}
    return {**d, "figures": fig, "verdicts": [{"target": t, "figure": x, "limit": l, "met": bool(m)} for t, x, l, m in v],
            "imperfections": imp, "seconds": time.monotonic() - t0}


SWEEP_TARGETS = [
    ("xy", "X/Y ε beyond the realised noise ×floor (standing ≤ 0.5×; moving ≤ 3×, rough ≤ 5×; issue 9)"),
    ("acc", "in-plane acc error, worst axis [mg] (standing ≤ 0.1 vertical / 0.5 horizontal; moving ≤ 0.4; issue 9)"),
    ("z", "Z: abs(ε_Z) ×static (≤ 0.5×, or a drift draw; issue 9)"),
    ("axial_acc", "axial acc error [mg], vertical axis (≤ 0.1; issue 19 item 4)"),
    ("nav_pos60", "nav horizontal position 60 s ×floor (≤ 2×, `continuous`; issue 18)"),
    ("nav_pos120", "nav horizontal position 120 s ×floor (≤ 2×)"),
    ("nav_heading120", "nav heading 120 s ×floor (≤ 3×)"),
    ("aided_pos60", "GNSS/INS outage: horizontal position 60 s ×raw sensor (≤ 1×, `--aided`; issue 18)"),
    ("aided_pos120", "GNSS/INS outage: horizontal position 120 s ×raw sensor (≤ 0.7×)"),
]


# The platform's rate (not a sweep dimension: every sweep draw turns at 150 °/s): one
# randomized sensor and installation on the `drive` profile, each axis, at other rates and
# turning the other way.
RATES_BEGIN = "<!-- rates:begin (scripts/experiments.sh --rates --write-docs rewrites this section) -->"
RATES_END = "<!-- rates:end -->"
PLATFORM_RATES_DPS = [60.0, 150.0, 300.0, -150.0]
RATES_DRAW = {"profile": "drive", "rate": 100, "sampling": "mean", "randomize": 12345, "seed": 7}


def run_draws(runner, draws, jobs, label, t_start):
    """sweep_one for every draw, at most 2 at a time: {draw: its result}. A draw that fails is a
    row that says so, not a lost sweep. `label(i)`: the progress line's text ({k}: the count)."""
    import time
    results = {}
    with cf.ThreadPoolExecutor(max_workers=max(1, min(2, jobs))) as pool_:
        futs = {pool_.submit(sweep_one, runner, d): d["draw"] for d in draws}
        for k, fut in enumerate(cf.as_completed(futs)):
            i = futs[fut]
            try:
                results[i] = fut.result()
            except Exception as e:
                results[i] = {**next(d for d in draws if d["draw"] == i), "error": str(e)[:500], "figures": {},
                              "verdicts": []}
            print(label(i).format(k=k + 1) + f" ({time.monotonic() - t_start:.0f} s)", file=sys.stderr)
    return results


class PlatformRateRunner(SweepRunner):
    def __init__(self, bindir, work, t_eval, standstill, rates):
        super().__init__(bindir, work, t_eval, standstill)
        self.rates = rates  # draw index → platform.rate_dps

    def sim_sets(self, d, static):
        return [] if static else ["--set", f"platform.rate_dps={self.rates[d['draw']]:g}"]


def rates_section(bindir, jobs, t_eval, standstill):
    """The sweep's figures and verdicts of one draw at each platform rate and axis: Markdown lines, data."""
    import time
    t_start = time.monotonic()
    work = tempfile.mkdtemp(prefix="rimu-rates-")
    cases = [(r, m) for r in PLATFORM_RATES_DPS for m in MOUNTINGS]
    runner = PlatformRateRunner(bindir, work, t_eval, standstill, {i: r for i, (r, _) in enumerate(cases)})
    draws = [{**RATES_DRAW, "draw": i, "mounting": m} for i, (_, m) in enumerate(cases)]
    results = run_draws(runner, draws, jobs,
                        lambda i: f"[rates {{k}}/{len(cases)}] {cases[i][0]:g} °/s {cases[i][1]}", t_start)
    import shutil
    shutil.rmtree(work, ignore_errors=True)
    lines = []
    P = lines.append
    P(RATES_BEGIN)
    P("## The platform's rate")
    P("")
    P(f"Produced by `scripts/experiments.sh --rates` ({(time.monotonic() - t_start) / 60:.1f} min). Every sweep draw "
      "turns at 150 °/s; here one draw (`rimu-sim --randomize "
      f"{RATES_DRAW['randomize']} --seed {RATES_DRAW['seed']}`, the `{RATES_DRAW['profile']}` profile, "
      f"{RATES_DRAW['rate']} Hz `{RATES_DRAW['sampling']}`, standstill {standstill} s) turns at other rates and the "
      "other way (`platform.rate_dps`), scored as the sweep scores its draws (same targets).")
    P("")
    P("| platform rate [°/s] | axis | X/Y ×floor | acc [mg] | Z ×static | axial acc [mg] | nav pos 60 / 120 ×floor "
      "| nav heading 120 ×floor | aided pos 60 / 120 ×raw | missed | rm_quality |")
    P("|---|---|---|---|---|---|---|---|---|---|---|")
    for i, (rate, m) in enumerate(cases):
        r = results[i]
        if "error" in r:
            P(f"| {rate:g} | {m} | **failed**: {r['error'][:120]} |" + " |" * 8)
            continue
        f = r["figures"]
        missed = [x["target"] for x in r["verdicts"] if not x["met"]]
        P(f"| {rate:g} | {m} | {fmt(f['xy_excess'], 2)} | {fmt(f['acc_inplane_worst_mg'], 3)} | {fmt(f['z_ratio'], 3)} "
          f"| {fmt(f['axial_acc_mg'], 3)} | {fmt(f.get('nav_pos60'), 2)} / {fmt(f.get('nav_pos120'), 2)} "
          f"| {fmt(f.get('nav_heading120'), 2)} | {fmt(f.get('aided_pos60'), 2)} / {fmt(f.get('aided_pos120'), 2)} "
          f"| {', '.join(missed) if missed else 'none'} | {f.get('rm_quality') or '–'} |")
    P("")
    P(RATES_END)
    return lines, {"cases": [{"platform_rate_dps": c[0], **results[i]} for i, c in enumerate(cases)]}


def sweep_section(bindir, n, seed, jobs, t_eval, standstill):
    """Runs the sweep; returns (Markdown lines, the results as data)."""
    import time
    t_start = time.monotonic()
    work = tempfile.mkdtemp(prefix="rimu-sweep-")
    runner = SweepRunner(bindir, work, t_eval, standstill)
    draws = [sweep_draw_params(seed, i) for i in range(n)]
    results = run_draws(runner, draws, jobs, lambda i: f"[sweep {{k}}/{n}] draw {i}", t_start)
    elapsed = time.monotonic() - t_start
    import shutil
    shutil.rmtree(work, ignore_errors=True)
    rows = [results[i] for i in range(n)]

    lines = []
    P = lines.append
    P(SWEEP_BEGIN)
    P("## The sweep (issue 19 item 5)")
    P("")
    P(f"Produced by `scripts/experiments.sh --sweep {n} --seed {seed}` ({elapsed / 60:.1f} min with {min(2, jobs)} "
      f"processes). Each draw picks, from a seeded RNG: the sensor and installation imperfections (`rimu-sim "
      "--randomize`, docs/simulator.md \"Randomized imperfections\"), the motion (standing or `gentle` / `drive` / "
      "`rough`), the platform axis (`vehicle.mounting` vertical / lateral / longitudinal), the output rate (40 / 100 / "
      "1000 Hz) and the sampling (`mean`, `point`, or `increments`: `mean` with DeltaQ/DeltaV and rimud's "
      "`device.inertial: increments`). rimud `increment` (P = 4, site latitude, axis azimuth) gives the Eq. (3) "
      f"figures (`rimuctl eval --at {t_eval:g}`, standing from {SWEEP_WINDOW_FROM:g} s, moving "
      f"{AFTER_MOTION_S:g} s after the first motion, standstill {standstill} s); rimud `continuous` the navigation "
      f"yardstick's (`rimuctl eval --nav --window {NAV_WINDOW_S}`, driving draws; ×(floor + axial instability): "
      "against the white noise plus the draw's own gyro bias instability on the platform axis) and the aided one's "
      f"(`--aided --aided-for {SweepRunner(bindir, None, t_eval, standstill).aided_for():g}`: outages of a GNSS/INS "
      "filter, against the raw sensor of the static twin through the same filter). Z ×static: against the same draw "
      "with the platform never turning (the static twin). 2 s spread: what Eq. (3)'s means cannot see, the errors "
      "that follow the motion — the standard deviation over 2 s blocks of `continuous` output while the vehicle "
      "moves (the Eq. (3) window) of each block's mean error, beyond the draw's own realised white noise and gyro "
      "bias instability (`rimuctl eval --block 2`); gyro in-plane (the worse axis) / axial [°/h], in-plane "
      "accelerometer (the worse axis) [mg]. The axial gyro's figure keeps the bias filter's own following of the "
      "instability at the stops (8–14 °/h when standing).")
    P("")
    P("| draw | motion | axis | rate | sampling | randomize / seed | X/Y ×floor | acc [mg] | Z ×static | axial acc [mg] "
      "| nav pos 60 / 120 ×floor | nav heading 120 ×floor | nav pos 60 / 120, heading ×(floor + axial instability) "
      "| aided pos 60 / 120 ×raw | 2 s spread: gyro X/Y / Z [°/h], acc X/Y [mg] | missed | rm_quality |")
    P("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        f = r["figures"]
        if "error" in r:
            P(f"| {r['draw']} | {r['profile']} | {r['mounting']} | {r['rate']} | {r['sampling']} | "
              f"{r['randomize']} / {r['seed']} | **failed**: {r['error'][:120]} |" + " |" * 11)
            continue
        missed = [x["target"] for x in r["verdicts"] if not x["met"]]
        nav = (f"{fmt(f.get('nav_pos60'), 2)} / {fmt(f.get('nav_pos120'), 2)}" if "nav_pos60" in f else "–")
        nav_axial = (f"{fmt(f.get('nav_axial_pos60'), 2)} / {fmt(f.get('nav_axial_pos120'), 2)}, "
                     f"{fmt(f.get('nav_axial_heading120'), 2)}" if "nav_axial_pos60" in f else "–")
        aided = (f"{fmt(f.get('aided_pos60'), 2)} / {fmt(f.get('aided_pos120'), 2)}" if "aided_pos60" in f else "–")
        spread = (f"{fmt(f['blk_gyro_xy_dph'], 1)} / {fmt(f['blk_gyro_z_dph'], 1)}, {fmt(f['blk_acc_xy_mg'], 3)}"
                  if "blk_gyro_z_dph" in f else "–")
        P(f"| {r['draw']} | {r['profile']} | {r['mounting']} | {r['rate']} | {r['sampling']} | {r['randomize']} / {r['seed']} "
          f"| {fmt(f['xy_excess'], 2)} | {fmt(f['acc_inplane_worst_mg'], 3)} | {fmt(f['z_ratio'], 3)} | "
          f"{fmt(f['axial_acc_mg'], 3)} | {nav} | {fmt(f.get('nav_heading120'), 2) if 'nav_heading120' in f else '–'} | "
          f"{nav_axial} | {aided} | {spread} | {', '.join(missed) if missed else 'none'} | {f.get('rm_quality') or '–'} |")
    P("")
    P("### Per target")
    P("")
    P("| target | draws it applies to | met | worst draw (figure, limit) |")
    P("|---|---|---|---|")
    summary = {}
    for key, label in SWEEP_TARGETS:
        vs = [(r["draw"], x) for r in rows for x in r["verdicts"] if x["target"] == key]
        met = sum(1 for _, x in vs if x["met"])
        worst = max(vs, key=lambda dx: dx[1]["figure"] / dx[1]["limit"] if finite(dx[1]["figure"]) else float("inf"),
                    default=None)
        summary[key] = {"applies": len(vs), "met": met,
                        "worst_draw": worst[0] if worst else None, "worst_figure": worst[1]["figure"] if worst else None}
        wtxt = f"draw {worst[0]}: {fmt(worst[1]['figure'], 3)} (≤ {worst[1]['limit']:g})" if worst else "–"
        P(f"| {label} | {len(vs)} | {met} | {wtxt} |")
    failed = [r["draw"] for r in rows if "error" in r]
    all_met = sum(1 for r in rows if "error" not in r and all(x["met"] for x in r["verdicts"]))
    P("")
    P(f"{all_met} of {n} draws meet every target that applies to them" +
      (f"; draws {failed} failed to run." if failed else "."))
    P("")
    P(SWEEP_END)
    data = {"n": n, "seed": seed, "t_eval": t_eval, "standstill_s": standstill, "elapsed_s": elapsed,
            "draws": rows, "summary": summary, "all_met": all_met, "failed": failed}
    return lines, data


def sweep_complete(data, nav_120=True, aided_120=True):
    """What is missing from a sweep's results (empty: every draw ran and every figure is finite)."""
    problems = []
    for r in data["draws"]:
        if "error" in r:
            problems.append(f"draw {r['draw']}: {r['error']}")
            continue
        need = ["xy", "acc", "z"] + (["axial_acc"] if r["mounting"] == "vertical" else []) + \
               (["nav_pos60", "aided_pos60"] + (["nav_pos120", "nav_heading120"] if nav_120 else []) +
                (["aided_pos120"] if aided_120 else []) if r["profile"] != "none" else [])
        have = {x["target"]: x["figure"] for x in r["verdicts"]}
        for t in need:
            if t not in have or not finite(have[t]):
                problems.append(f"draw {r['draw']}: {t} = {have.get(t)}")
        if r["profile"] != "none":  # the errors that follow the motion (no target: a figure)
            for k in ("blk_gyro_xy_dph", "blk_gyro_z_dph", "blk_acc_xy_mg"):
                if not finite(r["figures"].get(k)):
                    problems.append(f"draw {r['draw']}: {k} = {r['figures'].get(k)}")
    return problems


def write_section(path, section_lines, begin, end):
    """Replaces the section between `begin` and `end` of `path` (or appends it)."""
    text = open(path).read() if os.path.exists(path) else ""
    b, e = text.find(begin), text.find(end)
    block = "\n".join(section_lines) + "\n"
    if b >= 0 and e > b:
        text = text[:b] + block + text[e + len(end):].lstrip("\n")
    else:
        text = text.rstrip("\n") + "\n\n" + block
    with open(path + ".tmp", "w") as f:
        f.write(text)
    os.replace(path + ".tmp", path)

def write_motion_section(path, motion_lines):
    """Replaces the motion section of `path` (or appends it), leaving the rest as it is."""
    write_section(path, motion_lines, MOTION_BEGIN, MOTION_END)


def rms(xs):
    return math.sqrt(sum(x * x for x in xs) / len(xs)) if xs else float("nan")


def fmt(x, nd=3):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "–"
    return f"{x:.{nd}f}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", default=os.path.join(ROOT, "build", "release", "bin"))
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "results.md"))
    ap.add_argument("--plot", default=os.path.join(ROOT, "docs", "results-plot.png"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--quick", action="store_true", help="one rate, fewer variants (a smoke run)")
    ap.add_argument("--motion", action="store_true",
                    help="only the moving-vehicle table: replaces its section of --out, keeps the rest")
    ap.add_argument("--no-motion", action="store_true", help="leave the moving-vehicle table out")
    ap.add_argument("--nav", action="store_true",
                    help="only the navigation yardstick's table: replaces its section of --out, keeps the rest")
    ap.add_argument("--no-nav", action="store_true", help="leave the navigation yardstick's table out")
    ap.add_argument("--sweep", type=int, metavar="N",
                    help="the sweep of issue 19: N random draws (N >= 40 for the real thing); writes --sweep-out")
    ap.add_argument("--seed", type=int, default=1, help="with --sweep: the draws' seed")
    ap.add_argument("--terrain", type=float, default=None,
                    help="scale the drives' road slopes (vehicle.terrain; 0: level roads, the simulator before "
                         "session 23)")
    ap.add_argument("--sweep-out", default=os.path.join(ROOT, "build", "experiments"),
                    help="with --sweep: the folder for sweep.md and sweep.json")
    ap.add_argument("--sweep-t", type=float, default=T, help="with --sweep: the Eq. (3) window [s] (default 300)")
    ap.add_argument("--sweep-standstill", type=int, default=SWEEP_STANDSTILL_S,
                    help="with --sweep: the standstill before driving [s] (default 150)")
    ap.add_argument("--rates", action="store_true",
                    help="one randomized draw at platform rates 60, 150, 300 and -150 deg/s on each axis (~5 min): "
                         "writes build/experiments/rates.json (--write-docs: also its section of --out)")
    ap.add_argument("--write-docs", action="store_true", help="with --sweep or --rates: also rewrite its section of --out")
    ap.add_argument("--assert-targets", action="store_true",
                    help="with --sweep: exit 1 when a draw misses a target (also RIMU_SWEEP_ASSERT=1); "
                         "without it the exit status says only whether every draw ran and every figure is there")
    args = ap.parse_args()
    global TERRAIN
    TERRAIN = args.terrain
    seeds = list(range(1, args.seeds + 1))
    if args.sweep is not None:
        if args.sweep < 1:
            ap.error("--sweep N needs N >= 1")
        lines, data = sweep_section(args.bin, args.sweep, args.seed, args.jobs, args.sweep_t, args.sweep_standstill)
        os.makedirs(args.sweep_out, exist_ok=True)
        with open(os.path.join(args.sweep_out, "sweep.md"), "w") as f:
            f.write("\n".join(lines) + "\n")
        with open(os.path.join(args.sweep_out, "sweep.json"), "w") as f:
            json.dump(data, f, indent=1)
        if args.write_docs:
            write_section(args.out, lines, SWEEP_BEGIN, SWEEP_END)
        print("\n".join(lines))
        sr = SweepRunner(args.bin, None, args.sweep_t, args.sweep_standstill)
        problems = sweep_complete(data, sr.nav_120(), sr.aided_120())
        for p_ in problems:
            print(f"experiments.py: incomplete: {p_}", file=sys.stderr)
        if problems:
            sys.exit(2)
        if (args.assert_targets or os.environ.get("RIMU_SWEEP_ASSERT") == "1") and data["all_met"] != args.sweep:
            print(f"experiments.py: {args.sweep - data['all_met']} draws miss a target", file=sys.stderr)
            sys.exit(1)
        return
    if args.rates:
        lines, data = rates_section(args.bin, args.jobs, args.sweep_t, args.sweep_standstill)
        os.makedirs(args.sweep_out, exist_ok=True)
        with open(os.path.join(args.sweep_out, "rates.json"), "w") as f:
            json.dump(data, f, indent=1)
        if args.write_docs:
            write_section(args.out, lines, RATES_BEGIN, RATES_END)
        print("\n".join(lines))
        if any("error" in c for c in data["cases"]):
            sys.exit(2)
        return
    if args.motion:
        lines = motion_section(args.bin, seeds, args.jobs)
        write_motion_section(args.out, lines)
        print("\n".join(lines))
        return
    if args.nav:
        lines = nav_section(args.bin, seeds, args.jobs)
        write_section(args.out, lines, NAV_BEGIN, NAV_END)
        print("\n".join(lines))
        return

    work = tempfile.mkdtemp(prefix="rimu-exp-")
    runner = Runner(args.bin, work)
    seeds = list(range(1, args.seeds + 1))
    rates = RATES[:1] if args.quick else RATES
    jobs = [(c, r, s) for c in CASES for r in rates for s in seeds]
    results = {}
    with cf.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futs = {pool.submit(one_seed, runner, c, r, s): (c, r, s) for (c, r, s) in jobs}
        for i, fut in enumerate(cf.as_completed(futs)):
            key = futs[fut]
            results[key] = fut.result()
            print(f"[{i + 1}/{len(jobs)}] {key[0]} {key[1]} Hz seed {key[2]}", file=sys.stderr)

    floor = next(iter(results.values()))[next(iter(next(iter(results.values()))))]["floor"]
    lines = []
    P = lines.append
    P("# Results: the paper's experiments on the simulator")
    P("")
    P("Produced by `scripts/experiments.sh` (do not edit by hand). Each figure is Eq. (3) at "
      f"T = {T:.0f} s over a window starting {WINDOW_FROM - LOCKED_S - RAMP_S:.0f} s after spin-up, "
      f"{len(seeds)} seeds per case; 'rms' is over the seeds, 'worst' the largest magnitude.")
    P("")
    P("Simulated set-up: MTi-1 figures of the paper's Table 1 (gyro 10 °/h, 0.007 °/s/√Hz; accelerometer "
      "0.03 mg, 120 µg/√Hz), turn-on gyro biases like the paper's static column, 150 °/s, 2 % once-per-rev "
      "rate ripple, 0.25° mount tilt, 4 mm lever arm, magnets off by up to 0.5°, 0.1 % axial gyro scale error "
      "(config/examples/sim-*.json). The samples are interval means as the MTi-1 reports them "
      "(`sensor.sampling` `mean`, since issue 19): every output rate averages the same internal 1000 Hz "
      "samples and noise draws, so a 40 Hz and a 100 Hz run of one seed differ only by the averaging "
      "(their Eq. (3) figures agree to the third decimal). Gravity is normal gravity at 50.45°.")
    P("")
    P(f"White-noise floor at T: ε = {floor['eps_deg']:.4f}°, ΔV = {floor['dv_m_s']:.3f} m/s, ΔS = {floor['ds_km']:.4f} km.")
    P("")

    def collect(case, rate, mode, p, axis, key):
        vals = []
        for s in seeds:
            r = results.get((case, rate, s), {}).get((mode, p))
            if r:
                vals.append(r["axes"][axis][key])
        return vals

    # Table-2 style: the paper beside ours (100 Hz and 40 Hz, RMS over seeds, signed mean shown).
    for rate in rates:
        P(f"## Table 2, side by side ({rate} Hz raw)")
        P("")
        P("| quantity | axis | paper static | ours static (rms) | paper RM vertical | ours `paper` P=4 vertical | ours `increment` vertical "
          "| paper RM horizontal | ours `paper` P=4 horizontal | ours `increment` horizontal |")
        P("|---|---|---|---|---|---|---|---|---|---|")
        for q, key, nd in (("ε [deg]", "eps_deg", 3), ("ΔV [m/s]", "dv_m_s", 2), ("ΔS [km]", "ds_km", 3)):
            pk = {"eps_deg": "eps", "dv_m_s": "dv", "ds_km": "ds"}[key]
            for ai, axis in enumerate("xyz"):
                row = [q, axis.upper(), fmt(PAPER["static"][pk][ai], 2),
                       fmt(rms(collect("static", rate, "increment", 4, axis, key)), nd),
                       fmt(PAPER["vertical"][pk][ai], 2),
                       fmt(rms(collect("vertical", rate, "paper", 4, axis, key)), nd),
                       fmt(rms(collect("vertical", rate, "increment", 4, axis, key)), nd),
                       fmt(PAPER["horizontal"][pk][ai], 2),
                       fmt(rms(collect("horizontal", rate, "paper", 4, axis, key)), nd),
                       fmt(rms(collect("horizontal", rate, "increment", 4, axis, key)), nd)]
                P("| " + " | ".join(row) + " |")
        P("")

    # Every mode and P against the targets.
    P("## Every mode and P (X/Y ε in multiples of the floor)")
    P("")
    P("| case | rate | mode | P | X/Y ε rms/floor | X/Y ε worst/floor | seeds > 3× (noise draws) "
      "| X/Y beyond realised noise worst/floor | X/Y ΔV rms/floor "
      "| in-plane acc err rms [mg] | Z ε rms [deg] | Z ε worst/static | Z seeds > 0.5× static (drift draws) |")
    P("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    verdicts = []
    for case in CASES[1:]:
        for rate in rates:
            static_z = {s: abs(results[("static", rate, s)][("increment", 4)]["axes"]["z"]["eps_deg"]) for s in seeds}
            for mode in MODES:
                for p in POINTS:
                    xy_ratio, xy_dv, acc_mg, above, draws, z_ratio, z_eps = [], [], [], 0, 0, [], []
                    xy_excess = []
                    z_above = z_draws = 0
                    for s in seeds:
                        r = results[(case, rate, s)][(mode, p)]
                        for axis in "xy":
                            a = r["axes"][axis]
                            xy_ratio.append(a["eps_over_floor"])
                            xy_dv.append(a["dv_over_floor"])
                            if "eps_excess_deg" in a:
                                xy_excess.append(abs(a["eps_excess_deg"]) / floor["eps_deg"])
                            acc_mg.append(a["acc_err_mg"])
                            if a["eps_over_floor"] > 3.0:
                                above += 1
                                if "eps_excess_deg" in a and abs(a["eps_excess_deg"]) <= 1.5 * floor["eps_deg"]:
                                    draws += 1
                        z = abs(r["axes"]["z"]["eps_deg"])
                        z_eps.append(z)
                        z_ratio.append(z / static_z[s] if static_z[s] > 0 else float("nan"))
                        if z > 0.5 * static_z[s]:
                            z_above += 1
                            beyond = r["axes"]["z"].get("eps_beyond_noise_and_drift_deg")
                            if beyond is not None and abs(beyond) <= 0.5 * static_z[s]:
                                z_draws += 1
                    row = [case, f"{rate} Hz", mode, str(p), fmt(rms(xy_ratio), 2), fmt(max(xy_ratio), 2),
                           f"{above} ({draws})", fmt(max(xy_excess), 2) if xy_excess else "–", fmt(rms(xy_dv), 2), fmt(rms(acc_mg), 3), fmt(rms(z_eps), 3),
                           fmt(max(z_ratio), 3), f"{z_above} ({z_draws})"]
                    P("| " + " | ".join(row) + " |")
                    verdicts.append(((case, rate, mode, p), rms(xy_ratio), max(xy_ratio), above - draws,
                                     rms(xy_dv), max(abs(x) for x in acc_mg), max(z_ratio), z_above - z_draws,
                                     max(xy_excess) if xy_excess else None))
    P("")
    P("## Axial (Z) error per seed (`increment`, P = 4)")
    P("")
    P("Each seed's ε_Z split with the simulator's truth (scripts/experiments.py `z_breakdown`): the locked "
      "bias estimate's error, the scale estimate's error (and what made it: the white noise and the bias "
      "drift inside the scale's revolution window W, and the locked bias error, which the scale takes up "
      "again; 'W other' is what of the scale's error these leave: W's angle measurement), the bias drift "
      "in the eval window and its white noise; 'rest' is what all these leave. At the "
      "calibration rate the locked bias error cancels (bias est. + its share in the scale ≈ 0), so what "
      "remains is the drift since W, the two white-noise draws and the rest. 'limit' = |drift since W + "
      "eval noise|: a seed whose limit alone exceeds 0.5× static meets the target with a start-up "
      "calibration only when its W noise happens to offset it. All in degrees over T = 300 s.")
    P("")
    P("| case | rate | seed | W [s] | static | ε_Z | ×static | bias est. | scale est. | W noise | W drift | locked-bias share "
      "| W other | drift in E | noise in E | rest | drift since W | limit / static |")
    P("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for case in CASES[1:]:
        for rate in rates:
            cols = {k: [] for k in ("eps", "bias_est", "scale_est", "scale_noise", "scale_drift", "scale_bias",
                                    "scale_other", "drift", "noise", "rest", "since")}
            for sd in seeds:
                zb = results[(case, rate, sd)][("increment", 4)].get("zb")
                stz = abs(results[("static", rate, sd)][("increment", 4)]["axes"]["z"]["eps_deg"])
                if not zb:
                    P(f"| {case} | {rate} Hz | {sd} | – | {stz:.3f} | – |" + " – |" * 12)
                    continue
                since = zb["drift"] + zb["scale_drift"]
                limit = abs(since + zb["noise"])
                for k in cols:
                    cols[k].append(since if k == "since" else zb[k])
                P(f"| {case} | {rate} Hz | {sd} | {zb['w0']:.1f}–{zb['w1']:.1f} | {stz:.3f} | {zb['eps']:+.3f} | "
                  f"{abs(zb['eps']) / stz:.3f} | {zb['bias_est']:+.3f} | {zb['scale_est']:+.3f} | {zb['scale_noise']:+.3f} | "
                  f"{zb['scale_drift']:+.3f} | {zb['scale_bias']:+.3f} | {zb['scale_other']:+.3f} | "
                  f"{zb['drift']:+.3f} | {zb['noise']:+.3f} | "
                  f"{zb['rest']:+.3f} | {since:+.3f} | {limit / stz:.3f}{' **(> 0.5)**' if limit > 0.5 * stz else ''} |")
            if cols["eps"]:
                P(f"| {case} | {rate} Hz | rms | | | {rms(cols['eps']):.3f} | | {rms(cols['bias_est']):.3f} | "
                  f"{rms(cols['scale_est']):.3f} | {rms(cols['scale_noise']):.3f} | {rms(cols['scale_drift']):.3f} | "
                  f"{rms(cols['scale_bias']):.3f} | {rms(cols['scale_other']):.3f} | {rms(cols['drift']):.3f} | "
                  f"{rms(cols['noise']):.3f} | "
                  f"{rms(cols['rest']):.3f} | {rms(cols['since']):.3f} | |")
    P("")
    P("## Targets (issue 3)")
    P("")
    P("The axial (Z) gyro is not modulated: its bias instability (10 °/h, a Gauss–Markov process with "
      "σ ≈ 16 °/h and τ = 30 s in the simulator) wanders after the start-up calibration, and no RM can "
      "follow it. The simulator's truth carries that realised drift (`nb`), and a seed whose Z error "
      "beyond its own noise and drift since the calibration (for Z: since the axial scale's revolution "
      "window W, which at the calibration rate is where the bias is effectively measured; `rimuctl eval` "
      "reads W from the `axial_calibrated` event) is ≤ 0.5× static is counted as a drift draw, as a "
      "white-noise draw is for X/Y. The per-seed table above shows the split.")
    P("")
    P("| target | measured | met |")
    P("|---|---|---|")

    def target(name, measured, ok):
        P(f"| {name} | {measured} | {'yes' if ok else '**no**'} |")

    for (case, rate, mode, p), r_rms, r_max, shortfalls, dv_rms, acc_max, z_max, z_short, xs_max in verdicts:
        if mode == "increment" and p == 4:
            target(f"`increment` {case} {rate} Hz: X/Y ε rms ≤ 1.5× floor, every seed ≤ 3× (or a noise draw)",
                   f"rms {r_rms:.2f}×, worst {r_max:.2f}×, {shortfalls} shortfalls", r_rms <= 1.5 and shortfalls == 0)
            target(f"`increment` {case} {rate} Hz: X/Y ΔV rms ≤ 1.5× floor", f"{dv_rms:.2f}×", dv_rms <= 1.5)
            target(f"`increment` {case} {rate} Hz: Z ε ≤ 0.5× static on every seed", f"worst {z_max:.3f}×", z_max <= 0.5)
            target(f"`increment` {case} {rate} Hz: Z ε beyond the realised white noise and axial bias drift ≤ 0.5× static on every seed",
                   f"{z_short} shortfalls", z_short == 0)
            if xs_max is not None:
                target(f"`increment` {case} {rate} Hz: X/Y ε beyond the realised noise ≤ 0.5× floor on every seed "
                       "(issue 9's sharper goal)", f"worst {xs_max:.2f}×", xs_max <= 0.5)
            if case == "vertical":
                target(f"`increment` vertical {rate} Hz: in-plane acc error ≤ 0.1 mg (issue 9)", f"worst {acc_max:.3f} mg",
                       acc_max <= 0.1)
            if case == "horizontal":
                target(f"`increment` horizontal {rate} Hz: in-plane acc error ≤ 0.5 mg", f"worst {acc_max:.3f} mg", acc_max <= 0.5)
        elif mode == "paper" and p == 4:
            # the paper's pattern: X/Y at least 10x below static; Z not better
            sx = [abs(results[("static", rate, s)][("increment", 4)]["axes"][a]["eps_deg"]) for s in seeds for a in "xy"]
            px = [abs(results[(case, rate, s)][("paper", 4)]["axes"][a]["eps_deg"]) for s in seeds for a in "xy"]
            target(f"`paper` {case} {rate} Hz: X/Y ε ≥ 10× below static", f"static rms {rms(sx):.2f}°, paper rms {rms(px):.3f}°",
                   rms(px) * 10 <= rms(sx))
        elif mode != "paper":
            target(f"`{mode}` P={p} {case} {rate} Hz: X/Y ε ≤ 3× floor (or a noise draw)",
                   f"rms {r_rms:.2f}×, worst {r_max:.2f}×, {shortfalls} shortfalls", shortfalls == 0)
    P("")
    P("The horizontal case's X/Y beyond the realised noise (issue 9's sharper goal; worst 0.29× in "
      "session 15) carries the in-plane gyros' g-sensitivity estimate since session 16 "
      "(docs/method-implementation.md \"The in-plane gyros' g-sensitivity\"). On a horizontal axis that "
      "error is a level gyro's bias which no rotation modulates, and rimud takes it from the standstill "
      "against the Earth's rate. This sensor has none (sim-horizontal.json: `g_sensitivity_dps_per_g` 0, "
      "the triad of before), so the estimate is the standing window's own noise, shrunk by the prior. X/Y ε "
      "itself falls (rms 1.04× → 0.66× the floor), because the estimate takes out part of the noise the "
      "window realised. The part beyond the realised noise rises to the size of that noise. A sensor with "
      "the datasheet's spread gains (the sweep below), and `rm.g_sensitivity: false` gives the figures of "
      "before exactly. The Z figures of both cases moved too (`increment` 100 Hz rms 0.089° → "
      "0.096°, seed 1 +0.017° → +0.036°): this table was last generated in session 11, and the axial bias's "
      "standstill refresh changed in sessions 12–15 (the revolution check, the tracked azimuth). Since "
      "session 18 the horizontal case's in-plane accelerometers' common scale is estimated at the standstill "
      "(InPlaneScale, docs/method-implementation.md): this sensor's scale errors are 0, and what the estimate "
      "takes (−23 ppm on seed 1) is mostly the lever arm's centripetal force, which the 2 % ripple at one cycle "
      "per turn leaves partly unmodulated along gravity; the in-plane acceleration error went from rms 0.027 "
      "to 0.009 mg at 100 Hz (0.028 → 0.011 mg at 40 Hz), Y ΔV rms from 2.25 to 2.18 m/s.")
    P("")

    # Tracking and faults (issue 3): a 1-hour run with 1 % axial scale error must never slip;
    # 5 % missed closures, 1 spurious closure per 100 s and 2 ms contact bounce must keep
    # X/Y ε within 3x the floor, with the counters telling what happened.
    P("## Tracking and reed faults (vertical axis, 100 Hz, `increment`, P = 4)")
    P("")
    P("| run | seed | outputs | cp checked | cp slips | truth missed / spurious | counted missed / spurious / debounced | tracking lost | X/Y ε / floor | X/Y ε beyond realised noise / floor |")
    P("|---|---|---|---|---|---|---|---|---|---|")
    fault_runs = [
        ("1 h, 1 % axial scale error", ["duration_s=3630", "sensor.gyro.scale_error_ppm=[0,0,10000]"], 3630.0),
        ("5 % missed, 1 spurious/100 s, 2 ms bounce", ["reed.miss_probability=0.05", "reed.spurious_rate_hz=0.01",
                                                      "reed.bounce_s=0.002"], None),
    ]
    fault_seeds = seeds[:3]
    for name, extra, dur in fault_runs:
        for s in fault_seeds:
            stream, truth = runner.simulate("vertical", 100, s, extra=tuple(extra))
            tag = os.path.splitext(stream)[0]
            jl = runner.replay(stream, "increment", 4, tag)
            closures, missed, spurious = [], 0, 0
            with open(truth) as f:
                for line in f:
                    if '"closure"' not in line:
                        continue
                    j = json.loads(line)
                    if j.get("type") != "closure":
                        continue
                    if j.get("missed"):
                        missed += 1
                    elif j.get("spurious"):
                        spurious += 1
                    elif not j.get("still") and not j.get("partial"):
                        closures.append((j["t"], j["magnet"]))
            closures.sort()
            import bisect
            times = [c[0] for c in closures]
            checked = slips = outputs = 0
            with open(jl) as f:
                for line in f:
                    if '"type":"imu"' not in line:
                        continue
                    j = json.loads(line)
                    outputs += 1
                    if "cp" not in j or not j["rm"]:
                        continue
                    i = bisect.bisect_left(times, j["t"])
                    best = min((abs(times[k] - j["t"]), k) for k in (i - 1, i) if 0 <= k < len(times))
                    if best[0] < 0.01:
                        checked += 1
                        if closures[best[1]][1] != j["cp"]:
                            slips += 1
            st = last_status(jl)
            c = st.get("counters", {})
            w_from = WINDOW_FROM if dur is None else dur - T - 5.0
            ev = runner.evaluate(jl, truth, window_from=w_from)
            xy = max(ev["axes"][a]["eps_over_floor"] for a in "xy")
            xy_excess = max(abs(ev["axes"][a]["eps_excess_deg"]) for a in "xy") / ev["floor"]["eps_deg"]
            P(f"| {name} | {s} | {outputs} | {checked} | {slips} | {missed} / {spurious} | "
              f"{c.get('edges_missed', '–')} / {c.get('edges_spurious', '–')} / {c.get('edges_debounced', '–')} | "
              f"{c.get('tracking_lost', '–')} | {xy:.2f} | {xy_excess:.2f} |")
            os.remove(jl)
            os.remove(stream)
            os.remove(truth)
    P("")
    P("The 1 h runs are evaluated over their last 300 s, the fault runs over the usual window. What the "
      "issue asks of the 1 h runs is tracking (cp slips 0, tracking lost 0); their X/Y columns show that "
      "compensation still works after an hour. 'Beyond realised noise' is ε minus the white noise the "
      "simulator drew in the window (`rimuctl eval` eps_excess_deg): the estimator's share, which includes "
      "the in-plane bias drift left after modulation.")
    P("")

    # The plot: one seed, increment vertical vs the static baseline.
    stream, truth = runner.simulate("vertical", 100, 1)
    base_stream, base_truth = runner.simulate("static", 100, 1)
    jl = runner.replay(stream, "increment", 4, os.path.splitext(stream)[0])
    bjl = runner.replay(base_stream, "increment", 4, os.path.splitext(base_stream)[0])
    runner.evaluate(jl, truth, baseline=bjl, plot=args.plot)
    P(f"![Eq. 3 error growth, increment mode, vertical axis, 100 Hz, seed 1, against the static run]({os.path.basename(args.plot)})")
    P("")
    if not args.no_motion:
        lines.extend(motion_section(args.bin, seeds, args.jobs))
    elif os.path.exists(args.out):
        # Keep the moving-vehicle section a previous run wrote.
        old = open(args.out).read()
        b, e = old.find(MOTION_BEGIN), old.find(MOTION_END)
        if b >= 0 and e > b:
            lines.extend(old[b:e + len(MOTION_END)].split("\n"))
    if not args.no_nav:
        lines.append("")
        lines.extend(nav_section(args.bin, seeds, args.jobs))
    elif os.path.exists(args.out):
        old = open(args.out).read()
        b, e = old.find(NAV_BEGIN), old.find(NAV_END)
        if b >= 0 and e > b:
            lines.append("")
            lines.extend(old[b:e + len(NAV_END)].split("\n"))
    if os.path.exists(args.out):
        # Keep the navigation section's reading (between its end and the sweep's section).
        old = open(args.out).read()
        e, b = old.find(NAV_END), old.find(SWEEP_BEGIN)
        if e >= 0 and b > e:
            reading = old[e + len(NAV_END):b].strip("\n")
            if reading:
                lines.extend(reading.split("\n"))
    if os.path.exists(args.out):
        # Keep the sweep's section and what follows it (its reading): `--sweep N
        # --write-docs` rewrites the section itself.
        old = open(args.out).read()
        b = old.find(SWEEP_BEGIN)
        if b >= 0:
            lines.append("")
            lines.extend(old[b:].rstrip("\n").split("\n"))
    with open(args.out, "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
