#!/usr/bin/env python3
"""Coverage of the calibration's 95 % intervals over seeded trials.

Runs `gravitas calibrate --trials N --format jsonl --manufactured` (each seed one unit) and
reports, per joint and parameter (gain alpha, offset beta): how often the interval holds the true value, the RMS error, and
the mean half-width over that RMS (an exact Gaussian interval has 1.96). Joints that did not
converge are counted and left out.

    tests/bench/interval_coverage.py [--gravitas build/release/bin/gravitas] \
        [--device two-link] [--seed 101] [--trials 500] [--nominal]
"""
import argparse
import json
import math
import subprocess
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--gravitas", default="build/release/bin/gravitas")
    ap.add_argument("--device", default="two-link")
    ap.add_argument("--seed", type=int, default=101)
    ap.add_argument("--trials", type=int, default=500)
    ap.add_argument("--dump", help="also write the per-joint rows to this JSONL file")
    ap.add_argument("--nominal", action="store_true",
                    help="every trial the nominal unit (default: each seed its own unit, "
                         "gravitas calibrate --manufactured)")
    a = ap.parse_args()
    cmd = [a.gravitas, "calibrate", "--device", a.device, "--seed", str(a.seed),
           "--trials", str(a.trials), "--format", "jsonl", "--quiet"]
    if not a.nominal:
        cmd.append("--manufactured")
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    rows = [json.loads(line) for line in out.splitlines() if line.strip()]
    if a.dump:
        with open(a.dump, "w") as f:
            f.write(out)
    params = (("alpha", "gain_deg_per_v", "true_gain_deg_per_v", "gain_ci95_deg_per_v"),
              ("beta", "offset_deg", "true_offset_deg", "offset_ci95_deg"))
    joints = sorted({r["joint"] for r in rows})
    print(f"{a.device}, seeds {a.seed}-{a.seed + a.trials - 1}")
    print(f"{'param':<8}{'n':>5}{'skipped':>9}{'cover %':>9}{'RMS err':>12}{'mean hw':>12}"
          f"{'hw/RMS':>8}{'mean err':>12}")
    for j in joints:
        for name, est, true, ci in params:
            n = skipped = covered = 0
            se = sum_e = sum_hw = 0.0
            for r in rows:
                if r["joint"] != j:
                    continue
                lo, hi = r[ci]
                if r["status"] != "converged" or r[est] is None or lo is None or hi is None:
                    skipped += 1
                    continue
                e = r[est] - r[true]
                n += 1
                covered += lo <= r[true] <= hi
                se += e * e
                sum_e += e
                sum_hw += 0.5 * (hi - lo)
            if n == 0:
                print(f"{name}{j:<3}{0:>5}{skipped:>9}")
                continue
            rms = math.sqrt(se / n)
            print(f"{name + str(j):<8}{n:>5}{skipped:>9}{100.0 * covered / n:>9.1f}{rms:>12.3e}"
                  f"{sum_hw / n:>12.3e}{sum_hw / n / rms:>8.2f}{sum_e / n:>12.3e}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
