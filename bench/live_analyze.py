#!/usr/bin/python3
"""Latency of one scripts/bench-live.sh run: joins live_probe's record with rimu-sim's
--write-log and prints one JSON object (µs, kernel receive time minus the time rimu-sim's
write() of the completing frame returned, both CLOCK_REALTIME).

  live_analyze.py WRITE_LOG PROBE_RECORD continuous|increment|raw [DEBOUNCE_S]

continuous: the frame of the message's own sample (t → SampleTimeFine).
increment:  messages with rm true only; the frame that completes the output: the engine
            emits a closure's increment once it is final, at the first sample at least
            rm.debounce_s (--debounce, 3 ms) after its opening edge (ReedDebouncer), so the
            first MTData2 frame after the first opening edge (level 0) later than the
            control point t whose sample is that late.
raw:        the last frame that ends exactly where the datagram ends (byte offsets).
"""
import bisect
import json
import sys

import numpy as np


def read_write_log(path):
    """Frames of the last reader connection, in write order: (kind, level, t, end,
    real_ns) with t the device time in s (an edge's: the last sample's + elapsed_us)."""
    frames = []
    last_t = 0.0
    with open(path) as f:
        for line in f:
            p = line.split()
            if not p:
                continue
            if p[0] == 'C':
                frames = []
            elif p[0] == 'S':
                last_t = int(p[1]) / 1e4
                frames.append(('S', 0, int(p[1]), int(p[2]), int(p[4]), last_t))
            elif p[0] == 'E':
                frames.append(('E', int(p[1]), int(p[2]), int(p[3]), int(p[5]), last_t + int(p[2]) * 1e-6))
    return frames


def tick_diff(a, b):
    """a − b in ticks, modulo 2³² (SampleTimeFine wraps)."""
    d = (a - b) % (1 << 32)
    return d - (1 << 32) if d >= (1 << 31) else d


def main():
    log_path, probe_path, mode = sys.argv[1], sys.argv[2], sys.argv[3]
    debounce = float(sys.argv[4]) if len(sys.argv) > 4 else 0.003
    frames = read_write_log(log_path)
    lat = []
    unmatched = 0
    if mode == 'raw':
        real = {f[3]: f[4] for f in frames}
        with open(probe_path) as f:
            for line in f:
                _, end, rx = (int(x) for x in line.split())
                if end in real:
                    lat.append(rx - real[end])
                else:
                    unmatched += 1  # the datagram ends inside a frame
    else:
        sample_at = {}
        for i, fr in enumerate(frames):
            if fr[0] == 'S':
                sample_at[fr[2]] = i
        opens = [i for i, fr in enumerate(frames) if fr[0] == 'E' and fr[1] == 0]
        open_t = [frames[i][5] for i in opens]
        with open(probe_path) as f:
            for line in f:
                _, _, ticks, rm, rx = (int(x) for x in line.split())
                if mode == 'continuous':
                    i = sample_at.get(ticks)
                    if i is None:
                        unmatched += 1
                        continue
                    lat.append(rx - frames[i][4])
                    continue
                if not rm:
                    continue
                # the opening edge after the control point, then the first sample the
                # debouncer releases the closure at
                t1 = ticks / 1e4
                k = bisect.bisect_right(open_t, t1)
                if k == len(opens):
                    unmatched += 1
                    continue
                j = opens[k]
                t_open = frames[j][5]
                n = j + 1
                while n < len(frames) and not (frames[n][0] == 'S' and frames[n][5] - t_open >= debounce):
                    n += 1
                if n == len(frames):
                    unmatched += 1
                    continue
                lat.append(rx - frames[n][4])
    a = np.array(lat, dtype=np.float64) / 1000.0
    out = {'matched': int(a.size), 'unmatched': unmatched}
    if a.size:
        out.update(p50_us=round(float(np.percentile(a, 50)), 1), p99_us=round(float(np.percentile(a, 99)), 1),
                   max_us=round(float(a.max()), 1), min_us=round(float(a.min()), 1))
    print(json.dumps(out))


if __name__ == '__main__':
    main()
