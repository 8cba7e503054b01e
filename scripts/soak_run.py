#!/usr/bin/python3
"""The soak of rimud (issue 11 item 4), run by scripts/soak.sh; Python standard library only.

    soak_run.py --bin DIR [--minutes N] [--out DIR] [--rate HZ] [--down-s S] [--warmup-s S]

One process plays everything, on one thread, so that every time it notes is on one clock
(CLOCK_MONOTONIC):

* rimu-sim --pty at --rate Hz (1000: the HR items at 921600 Bd), rimud reading it over the
  serial transport (config handshake, rm.mode continuous: one imu message a sample);
* 10 subscribers on their own UDP sockets: 4 permanent, 6 joining and leaving on a
  schedule (each join a new socket, so a new address; half leave with unsubscribe, half
  just go quiet and let the lease run out), renewing their 10 s lease every 3 s, checking
  the seq of imu and imu_raw for continuity and counting what they receive;
* faults on a schedule: SIGHUP to rimud (a reload with a live change: status_period_s),
  and "the device unplugged and back" (rimu-sim stopped, its pty gone, and started again
  at the same link path --down-s seconds later: a new device power-on, time from 0);
* rimud's VmRSS every 2 s and its status counters every 5 s (control socket).

At the end one JSON summary on stdout (also SUMMARY.json in --out) and exit 0 when every
criterion passed, 1 when one failed, 2 when the set-up failed.

Criteria:
* rss_flat: VmRSS at the end (mean of the last 5 samples) at most 5 % above VmRSS after
  warm-up (mean of the 5 samples from the end of the warm-up on);
* no_drops: rimud's drop counters 0 over the run: record_drops, send_errors, and samples_lost (PacketCounter gaps within a link: the
  device's frames lost on the way, which includes rimu-sim dropping frames rimud did not
  read in time; a device restart is not counted there); and no seq gap at any subscriber
  outside the fault windows. imu and imu_raw seq are counted by rimud's core over the
  samples it received, so the device's silence while unplugged is no gap: a gap is a lost
  datagram (queue overflow in rimud, or the subscriber's socket buffer, which the kernel
  counts in /proc/net/udp and the summary reports as client_socket_drops);
* served_again: after each fault every subscriber that was subscribed across it received
  data again (imu or imu_raw, whichever it takes) within 20 s of the fault's end (SIGHUP:
  the signal; unplug: the device's return).
"""

import argparse
import json
import os
import select
import signal
import socket
import subprocess
import sys
import tempfile
import time

LEASE_S = 10.0
RENEW_S = 3.0
RSS_EVERY_S = 2.0
STATUS_EVERY_S = 5.0
SERVED_LIMIT_S = 20.0
RSS_LIMIT_PCT = 5.0
IMU_PREFIX = b'{"type":"imu","v":1,"seq":'
RAW_PREFIX = b'{"type":"imu_raw","v":1,"seq":'


def now():
    return time.monotonic()


def free_udp_port():
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def seq_of(data, prefix):
    end = data.find(b",", len(prefix))
    return int(data[len(prefix):end])


def udp_drops():
    """Local port -> the kernel's receive-buffer drop count of loopback UDP sockets."""
    out = {}
    try:
        with open("/proc/net/udp") as f:
            next(f)
            for line in f:
                w = line.split()
                port = int(w[1].split(":")[1], 16)
                out[port] = out.get(port, 0) + int(w[-1])
    except OSError:
        pass
    return out


def terminate(proc, grace_s=5):
    """SIGTERM, then SIGKILL after grace_s; always reaped."""
    proc.send_signal(signal.SIGTERM)
    try:
        proc.wait(grace_s)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()

class Subscriber:
    def __init__(self, sid, streams, permanent, daemon, schedule=()):
        self.sid = sid
        self.streams = streams
        self.permanent = permanent
        self.daemon = daemon
        self.schedule = list(schedule)  # [(join_at, leave_at, polite)] relative to start
        self.sock = None
        self.port = None
        self.joined_at = None
        self.last_renewal = 0.0
        self.acked = False
        self.polite = True
        self.counts = {}
        self.last_seq = {}
        self.gaps = []        # (time, stream, missing)
        self.backwards = 0
        self.joins = 0
        self.first_data_after_join = []  # seconds from the subscribe to the first data
        self.waiting_first = False
        self.last_data = None
        self.socket_drops = 0
        self.pending = []     # fault indices waiting for the first data after the fault's end
        self.served = {}      # fault index -> seconds from the fault's end to the first data
        self.left = set()     # fault indices whose wait ended with a leave (within the limit)
        self.late = set()     # … with a leave after the limit, never served
        self.cookie = ""  # protocol 2: rimud's last challenge to this socket

    @property
    def request(self):
        return json.dumps({"cmd": "subscribe", "streams": self.streams, "lease_s": LEASE_S,
                           "cookie": self.cookie}, separators=(",", ":")).encode()

    @property
    def active(self):
        return self.sock is not None

    def data_streams(self):
        return [s for s in ("imu", "imu_raw") if s in self.streams]

    def join(self, t):
        s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4 << 20)
        s.connect(self.daemon)
        s.setblocking(False)
        self.sock = s
        self.port = s.getsockname()[1]
        self.joined_at = t
        self.last_seq = {}
        self.acked = False
        self.cookie = ""  # a new socket, a new address: a new proof
        self.waiting_first = True
        self.joins += 1
        self.send(self.request, t)
        self.last_renewal = t

    def send(self, data, t):
        try:
            self.sock.send(data)
        except OSError:
            pass

    def mark(self, fault, end):
        self.pending.append((fault, end))

    def leave(self, t, polite, drops):
        for f, end in self.pending:
            (self.late if t - end > SERVED_LIMIT_S else self.left).add(f)
        self.pending = []
        if polite:
            self.send(json.dumps({"cmd": "unsubscribe", "cookie": self.cookie}).encode(), t)
        self.socket_drops += drops.get(self.port, 0)
        self.sock.close()
        self.sock = None
        self.port = None

    def receive(self, t, on_message):
        while True:
            try:
                data = self.sock.recv(65536)
            except (BlockingIOError, InterruptedError):
                return
            except ConnectionRefusedError:
                continue  # rimud was not there for a moment (never in a soak)
            if data.startswith(IMU_PREFIX):
                self.data("imu", seq_of(data, IMU_PREFIX), t)
            elif data.startswith(RAW_PREFIX):
                self.data("imu_raw", seq_of(data, RAW_PREFIX), t)
            else:
                try:
                    m = json.loads(data)
                except ValueError:
                    continue
                kind = m.get("type")
                self.counts[kind] = self.counts.get(kind, 0) + 1
                if kind == "challenge" and isinstance(m.get("cookie"), str):
                    self.cookie = m["cookie"]  # prove we receive: subscribe again with it
                    self.send(self.request, t)
                    self.last_renewal = t
                    continue
                if kind == "ack":
                    self.acked = True
                on_message(self, m, t)

    def data(self, stream, seq, t):
        self.counts[stream] = self.counts.get(stream, 0) + 1
        last = self.last_seq.get(stream)
        if last is not None:
            if seq > last + 1:
                self.gaps.append((t, stream, seq - last - 1))
            elif seq <= last:
                self.backwards += 1
        self.last_seq[stream] = seq
        self.last_data = t
        if self.pending:
            for f, end in self.pending:
                self.served[f] = t - end
            self.pending = []
        if self.waiting_first:
            self.waiting_first = False
            self.first_data_after_join.append(t - self.joined_at)


class Soak:
    def __init__(self, a):
        self.a = a
        self.bin = a.bin
        self.out = a.out
        self.duration = a.minutes * 60.0
        self.warmup = a.warmup_s if a.warmup_s is not None else min(120.0, 0.2 * self.duration)
        self.port = free_udp_port()
        self.daemon = ("127.0.0.1", self.port)
        self.link = os.path.join(self.out, "mti")
        self.sim = None
        self.sim_runs = 0
        self.sim_summaries = []
        self.rimud = None
        self.t0 = None
        self.rss = []          # (t, VmRSS kB, RssAnon kB, RssFile kB)
        self.statuses = []     # (t, counters, state, connected)
        self.events = []       # (t, event, detail)
        self.faults = []
        self.reload_flip = False
        self.control = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.control.connect(self.daemon)
        self.control.setblocking(False)
        self.subs = []
        self.errors = []

    # --- the processes -------------------------------------------------------------------

    def write_config(self, status_period):
        cfg = {
            "device": {"transport": "serial", "serial": {"path": self.link, "baud": 921600},
                       "configure": True, "high_rate": True, "high_rate_hz": float(self.a.rate),
                       "usb_hotplug": False, "backoff_initial_s": 0.1, "backoff_max_s": 0.5},
            # every subscriber is on 127.0.0.1: one host to rimud
            "publish": {"control": f"127.0.0.1:{self.port}", "status_period_s": status_period,
                        "max_subscribers": 32, "max_leases_per_host": 16},
            "rm": {"mode": "continuous"},
            "site": {"latitude_deg": 50.45},
            "log": {"level": "info"},
            "state": {"directory": ""},
        }
        with open(os.path.join(self.out, "rimud.json.tmp"), "w") as f:
            json.dump(cfg, f, indent=2)
        os.replace(os.path.join(self.out, "rimud.json.tmp"), os.path.join(self.out, "rimud.json"))

    def start_sim(self):
        self.sim_runs += 1
        log = open(os.path.join(self.out, f"rimu-sim.{self.sim_runs}.log"), "w")
        duration = int(self.duration + 600)
        self.sim = subprocess.Popen(
            [os.path.join(self.bin, "rimu-sim"), "--config", self.a.sim_config,
             "--set", f"sensor.rate_hz={self.a.rate}", "--set", f"duration_s={duration}",
             "--seed", str(self.sim_runs), "--baud", "921600", "--pty", self.link],
            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=log)
        self.sim_log = log

    def stop_sim(self):
        if self.sim is None:
            return
        terminate(self.sim)
        self.sim_log.close()
        with open(os.path.join(self.out, f"rimu-sim.{self.sim_runs}.log")) as f:
            for line in f:
                if " after " in line and "MTData2 packets" in line:
                    self.sim_summaries.append(parse_sim_summary(line))
        self.sim = None

    def start_rimud(self):
        self.write_config(1.0)
        self.rimud_log = open(os.path.join(self.out, "rimud.log"), "w")
        self.rimud = subprocess.Popen([os.path.join(self.bin, "rimud"), "--config",
                                       os.path.join(self.out, "rimud.json")],
                                      stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                      stderr=self.rimud_log)

    def stop_all(self):
        for s in self.subs:
            if s.active:
                s.leave(now(), True, {})
        if self.rimud is not None and self.rimud.poll() is None:
            terminate(self.rimud)
        self.stop_sim()

    def status(self, timeout=1.0):
        """One status reply (or None) — only used before the soak runs."""
        try:
            self.control.send(self.status_request())
        except OSError:
            time.sleep(0.1)
            return None
        end = now() + timeout
        while now() < end:
            r, _, _ = select.select([self.control], [], [], end - now())
            if not r:
                break
            try:
                m = json.loads(self.control.recv(65536))
            except (ValueError, OSError):
                continue
            if self.take_challenge(m):
                self.control.send(self.status_request())
                continue
            if m.get("type") == "status":
                return m
        return None

    def status_request(self):
        return json.dumps({"cmd": "status", "cookie": getattr(self, "control_cookie", "")}).encode()

    def take_challenge(self, m):
        if m.get("type") == "challenge" and isinstance(m.get("cookie"), str):
            self.control_cookie = m["cookie"]
            return True
        return False

    def rss_kb(self):
        """(VmRSS, RssAnon, RssFile) in kB: the heap and stacks apart from the code and
        libraries paged in (a code path run for the first time grows RssFile, not a leak)."""
        got = {}
        try:
            with open(f"/proc/{self.rimud.pid}/status") as f:
                for line in f:
                    key = line.split(":", 1)[0]
                    if key in ("VmRSS", "RssAnon", "RssFile"):
                        got[key] = int(line.split()[1])
        except OSError:
            pass
        if "VmRSS" not in got:
            return None
        return got["VmRSS"], got.get("RssAnon", 0), got.get("RssFile", 0)

    # --- the plan ------------------------------------------------------------------------

    def plan(self):
        d = self.duration
        # Subscribers: 4 permanent, 6 coming and going (each with its own period and phase).
        perm = [["imu", "status", "event"], ["imu", "event"], ["imu", "imu_raw", "event"],
                ["imu_raw", "status"]]
        for i, st in enumerate(perm):
            self.subs.append(Subscriber(i, st, True, self.daemon, [(0.0, None, True)]))
        trans = [["imu"], ["imu", "imu_raw"], ["imu", "status", "event"], ["imu"],
                 ["imu_raw", "event"], ["imu", "status"]]
        for k, st in enumerate(trans):
            on = max(3.0, min(40.0 + 7 * k, d / 4))
            off = max(2.0, min(15.0 + 5 * k, d / 8))
            t = min(2.0 + 5.0 * k, d / 10)
            sched = []
            n = 0
            while t < d - 2.0:
                leave = min(t + on, d - 1.0)
                sched.append((t, leave, n % 2 == 0))
                n += 1
                t = leave + off
            self.subs.append(Subscriber(4 + k, st, False, self.daemon, sched))
        # Faults: alternately SIGHUP and unplug, evenly over the run after the first 10 %.
        n = max(2, round(d / 90.0))
        start = max(5.0, 0.1 * d)
        step = (d - start) / n
        self.down_s = self.a.down_s if self.a.down_s is not None else min(5.0, step / 4)
        for i in range(n):
            kind = "sighup" if i % 2 == 0 else "unplug"
            self.faults.append({"kind": kind, "at": start + i * step, "started": None, "ended": None})

    # --- the run -------------------------------------------------------------------------

    def run(self):
        self.plan()
        self.start_rimud()
        deadline = now() + 10
        while self.status() is None:
            if now() > deadline or self.rimud.poll() is not None:
                raise RuntimeError("rimud did not answer on its control socket within 10 s")
        self.start_sim()
        deadline = now() + 20
        while True:
            st = self.status()
            if st and st.get("link", {}).get("connected") and st.get("counters", {}).get("samples", 0) > 0:
                break
            if now() > deadline:
                raise RuntimeError("rimud did not get samples from rimu-sim within 20 s")
            time.sleep(0.2)
        self.t0 = now()
        next_rss = self.t0
        next_status = self.t0
        fault_i = 0
        sim_back_at = None
        while True:
            t = now()
            rel = t - self.t0
            if rel >= self.duration:
                break
            if self.rimud.poll() is not None:
                raise RuntimeError(f"rimud exited with {self.rimud.returncode} during the soak")
            # subscribers' joins, leaves and renewals
            drops = None
            for s in self.subs:
                if s.schedule:
                    join_at, leave_at, polite = s.schedule[0]
                    if not s.active and rel >= join_at:
                        s.join(t)
                        s.polite = polite
                    elif s.active and leave_at is not None and rel >= leave_at:
                        if drops is None:
                            drops = udp_drops()
                        s.leave(t, s.polite, drops)
                        s.schedule.pop(0)
                if s.active and t - s.last_renewal >= RENEW_S:
                    s.send(s.request, t)
                    s.last_renewal = t
            # faults
            if fault_i < len(self.faults) and rel >= self.faults[fault_i]["at"]:
                f = self.faults[fault_i]
                f["started"] = t
                f["subscribers"] = [s.sid for s in self.subs if s.active]
                if f["kind"] == "sighup":
                    self.reload_flip = not self.reload_flip
                    self.write_config(0.5 if self.reload_flip else 1.0)
                    self.rimud.send_signal(signal.SIGHUP)
                    f["ended"] = t
                    self.mark(fault_i, t)
                    fault_i += 1
                else:
                    self.stop_sim()
                    sim_back_at = now() + self.down_s
                    fault_i += 1
            if sim_back_at is not None and t >= sim_back_at:
                self.start_sim()
                self.faults[fault_i - 1]["ended"] = now()
                self.mark(fault_i - 1, self.faults[fault_i - 1]["ended"])
                sim_back_at = None
            if t >= next_rss:
                kb = self.rss_kb()
                if kb is not None:
                    self.rss.append((rel,) + kb)
                next_rss += RSS_EVERY_S
            if t >= next_status:
                try:
                    self.control.send(self.status_request())
                except OSError:
                    pass
                next_status += STATUS_EVERY_S
            # receive
            socks = [s.sock for s in self.subs if s.active] + [self.control]
            r, _, _ = select.select(socks, [], [], 0.02)
            t = now()
            for s in self.subs:
                if s.active and s.sock in r:
                    s.receive(t, self.on_message)
            if self.control in r:
                self.receive_control(t)
        # the end: the client-side drops of the sockets still open, a last status
        drops = udp_drops()
        for s in self.subs:
            if s.active:
                s.socket_drops += drops.get(s.port, 0)
        self.control.send(self.status_request())
        end = now() + 1.0
        while now() < end:
            r, _, _ = select.select([self.control], [], [], 0.1)
            if r and self.receive_control(now()):
                break

    def mark(self, i, end):
        """The fault's end: every subscriber there since its start waits for data again."""
        for s in self.subs:
            if s.active and s.sid in self.faults[i]["subscribers"]:
                s.mark(i, end)

    def receive_control(self, t):
        got = False
        while True:
            try:
                data = self.control.recv(65536)
            except (BlockingIOError, InterruptedError):
                return got
            except OSError:
                continue
            try:
                m = json.loads(data)
            except ValueError:
                continue
            if self.take_challenge(m):
                try:
                    self.control.send(self.status_request())
                except OSError:
                    pass
                continue
            if m.get("type") == "status":
                self.statuses.append((t - self.t0, m.get("counters", {}), m.get("state"),
                                      m.get("link", {}).get("connected")))
                got = True

    def on_message(self, sub, m, t):
        if m.get("type") == "event" and sub.sid == 0:
            self.events.append((t - self.t0, m.get("event"), m.get("detail", "")))

    # --- the summary ---------------------------------------------------------------------

    def summary(self):
        d = self.duration
        # fault windows and the time until every subscriber was served again
        windows = []
        fault_rows = []
        for i, f in enumerate(self.faults):
            if f["started"] is None:
                continue
            end = f["ended"] if f["ended"] is not None else f["started"]
            row = {"kind": f["kind"], "at_s": round(f["started"] - self.t0, 1)}
            if f["kind"] == "unplug":
                row["down_s"] = round(end - f["started"], 2)
                ups = [e for e in self.events if e[1] == "link_up" and e[0] >= end - self.t0]
                downs = [e for e in self.events if e[1] == "link_down" and e[0] >= f["started"] - self.t0]
                if downs:
                    row["link_down_after_s"] = round(downs[0][0] - (f["started"] - self.t0), 3)
                if ups:
                    row["link_up_after_return_s"] = round(ups[0][0] - (end - self.t0), 3)
            served = []
            unserved = []
            for s in self.subs:
                if i in s.served:
                    served.append(s.served[i])
                elif i in s.late or any(f_ == i for f_, _ in s.pending):
                    unserved.append(s.sid)  # still waiting at the end (or left too late)
            left = sum(1 for s in self.subs if i in s.left)
            row["subscribers"] = len(served) + len(unserved)
            row["served_again_all_s"] = round(max(served), 3) if served and not unserved else None
            row["unserved"] = unserved
            if left:
                row["left_before_served"] = left
            fault_rows.append(row)
            windows.append((f["started"] - self.t0 - 1.0, end - self.t0 + (max(served) if served else 0) + 2.0))

        def in_window(rel):
            return any(a <= rel <= b for a, b in windows)

        subs = []
        gaps_total = gaps_outside = missing_outside = 0
        for s in self.subs:
            g_out = [g for g in s.gaps if not in_window(g[0] - self.t0)]
            gaps_total += len(s.gaps)
            gaps_outside += len(g_out)
            missing_outside += sum(g[2] for g in g_out)
            subs.append({
                "id": s.sid, "permanent": s.permanent, "streams": s.streams, "joins": s.joins,
                "received": {k: v for k, v in sorted(s.counts.items())},
                "seq_gaps": len(s.gaps), "seq_gaps_outside_faults": len(g_out),
                "missing": sum(g[2] for g in s.gaps), "seq_backwards": s.backwards,
                "client_socket_drops": s.socket_drops,
                "first_data_after_subscribe_max_s": round(max(s.first_data_after_join), 3)
                if s.first_data_after_join else None,
            })
        # rimud's counters: the last status (the counters are totals over the run)
        last = self.statuses[-1][1] if self.statuses else {}
        drop_keys = ["record_drops", "send_errors", "samples_lost"]
        rimud_drops = {k: last.get(k) for k in drop_keys}
        first_seen = {}
        for rel, c, _, _ in self.statuses:
            for k in drop_keys:
                if k not in first_seen and (c.get(k) or 0) > 0:
                    first_seen[k] = round(rel, 1)
        other = {k: last.get(k) for k in ["samples", "frames", "bad_checksum", "resyncs", "bytes_skipped",
                                           "mtdata2_errors", "published", "imu_messages", "requests",
                                           "request_errors", "subscribers"]}
        # RSS
        rss = {"samples": len(self.rss), "warmup_s": round(self.warmup, 1)}
        rss_ok = False
        for col, name in ((1, ""), (2, "anon_"), (3, "file_")):
            kb = [x[col] for x in self.rss]
            pts = [(x[0], x[col]) for x in self.rss if x[0] >= self.warmup]
            after = [v for _, v in pts]
            if not kb or len(after) < 2:
                continue
            base = sum(after[:5]) / len(after[:5])
            end = sum(after[-5:]) / len(after[-5:])
            growth = 100.0 * (end - base) / base if base else 0.0
            slope = 0.0
            if len(pts) >= 3:
                mr = sum(r for r, _ in pts) / len(pts)
                mv = sum(v for _, v in pts) / len(pts)
                den = sum((r - mr) ** 2 for r, _ in pts)
                slope = sum((r - mr) * (v - mv) for r, v in pts) / den * 60.0 if den else 0.0
            rss.update({f"{name}start_kb": kb[0], f"{name}after_warmup_kb": round(base),
                        f"{name}end_kb": round(end), f"{name}max_kb": max(kb),
                        f"{name}growth_pct": round(growth, 2), f"{name}slope_kb_per_min": round(slope, 2)})
            if col == 1:
                rss_ok = growth <= RSS_LIMIT_PCT
        sim = {k: sum(x.get(k, 0) for x in self.sim_summaries)
               for k in ("samples", "packets", "sent", "dropped", "unsent", "garbled")}
        sim["runs"] = self.sim_runs
        link_events = {}
        for _, e, _ in self.events:
            if e in ("link_up", "link_down", "configured", "configure_failed", "stream_restarted",
                     "config_reloaded", "reload_failed", "reload_needs_restart", "overflow"):
                link_events[e] = link_events.get(e, 0) + 1
        counters_zero = all(v == 0 for v in rimud_drops.values())
        no_drops = counters_zero and gaps_outside == 0 and bool(self.statuses)
        served_ok = all(r["served_again_all_s"] is not None and r["served_again_all_s"] <= SERVED_LIMIT_S
                        for r in fault_rows) and bool(fault_rows)
        reloads = link_events.get("config_reloaded", 0)
        criteria = {
            "rss_flat": rss_ok,
            "no_drops": no_drops,
            "served_again": served_ok,
            "every_fault_seen": (reloads >= sum(1 for r in fault_rows if r["kind"] == "sighup")
                                 and link_events.get("link_up", 0) >= sum(1 for r in fault_rows
                                                                          if r["kind"] == "unplug")),
        }
        return {
            "duration_s": round(d, 1),
            "rate_hz": self.a.rate,
            "subscribers": subs,
            "messages_total": sum(sum(s.counts.get(k, 0) for k in ("imu", "imu_raw")) for s in self.subs),
            "seq_gaps": gaps_total,
            "seq_gaps_outside_faults": gaps_outside,
            "missing_outside_faults": missing_outside,
            "rimud_drops": rimud_drops,
            "rimud_counters": other,
            "rimud_drops_first_nonzero_at_s": first_seen,
            "rss": rss,
            "faults": fault_rows,
            "events": link_events,
            "rimu_sim": sim,
            "pass": criteria,
            "ok": all(criteria.values()),
        }


def parse_sim_summary(line):
    import re
    out = {}
    for key, pat in [("samples", r"after (\d+) samples"), ("packets", r"(\d+) MTData2 packets"),
                     ("sent", r"(\d+) sent,"), ("dropped", r"(\d+) dropped"), ("unsent", r"(\d+) unsent"),
                     ("garbled", r"(\d+) frames garbled")]:
        m = re.search(pat, line)
        if m:
            out[key] = int(m.group(1))
    return out


def main(argv):
    p = argparse.ArgumentParser(prog="soak_run.py")
    p.add_argument("--bin", required=True, help="the directory of rimud and rimu-sim (Release)")
    p.add_argument("--minutes", type=float, default=30.0)
    p.add_argument("--out", help="keep logs and SUMMARY.json here (default: a temporary directory)")
    p.add_argument("--rate", type=int, default=1000)
    p.add_argument("--down-s", type=float, help="seconds the device stays unplugged (default min(5, …))")
    p.add_argument("--warmup-s", type=float, help="warm-up before the RSS baseline (default min(120 s, 20 %%))")
    p.add_argument("--sim-config", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..",
                                                        "config", "examples", "sim-vertical.json"))
    a = p.parse_args(argv)
    if not a.minutes > 0:
        p.error("--minutes must be positive")
    keep = a.out is not None
    if keep:
        os.makedirs(a.out, exist_ok=True)
        a.out = os.path.abspath(a.out)
    else:
        a.out = tempfile.mkdtemp(prefix="rimu-soak.")
    soak = Soak(a)
    stop = {"signal": None}

    def on_signal(signo, frame):
        stop["signal"] = signo
        raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, on_signal)
    code = 0
    try:
        soak.run()
        soak.stop_all()
        with open(os.path.join(a.out, "rss.tsv"), "w") as f:
            f.write("t_s\tvmrss_kb\trss_anon_kb\trss_file_kb\n")
            for row in soak.rss:
                f.write("\t".join(f"{x:.1f}" if i == 0 else str(x) for i, x in enumerate(row)) + "\n")
        result = soak.summary()
        result["out"] = a.out if keep else None
        text = json.dumps(result, indent=2)
        print(text)
        with open(os.path.join(a.out, "SUMMARY.json"), "w") as f:
            f.write(text + "\n")
        code = 0 if result["ok"] else 1
    except KeyboardInterrupt:
        print("soak_run.py: interrupted", file=sys.stderr)
        code = 130
    except (RuntimeError, OSError) as e:
        print(f"soak_run.py: {e} (logs in {a.out})", file=sys.stderr)
        keep = True
        code = 2
    finally:
        soak.stop_all()
        if not keep:
            import shutil
            shutil.rmtree(a.out, ignore_errors=True)
    return code


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
