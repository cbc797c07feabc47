#!/usr/bin/env python3
"""Writes estimator/measured_check_spread.cpp: the quick check's spread per device model.

Runs `quick_check_sweep DEVICE FIRST LAST` (healthy units: each calibrated, its reference sweep
taken, then checked on a fresh plant of the unit) and writes, per joint, the root mean square
of the gain and offset drifts over those units. The drifts do not depend on the thresholds, so
the measurement does not depend on the table it writes.

    tests/bench/check_spread_table.py [--sweep build/release/bin/quick_check_sweep] \
        [--jobs 2] --units two-link:1-200 --units six-dof:1-100 \
        --output estimator/measured_check_spread.cpp
"""
import argparse
import csv
import io
import math
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

from table_writer import measured_models, recorded_command, write_table


def sweep(tool, device, first, last):
    out = subprocess.run([tool, device, str(first), str(last)], check=True,
                         capture_output=True, text=True).stdout
    return list(csv.DictReader(io.StringIO(out)))


def measure(tool, device, first, last, jobs):
    step = max(1, math.ceil((last - first + 1) / jobs))
    chunks = [(a, min(last, a + step - 1)) for a in range(first, last + 1, step)]
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        parts = pool.map(lambda c: sweep(tool, device, c[0], c[1]), chunks)
    rows = [r for part in parts for r in part if r["fault"] == "healthy"]
    failed = sorted({r["seed"] for part in parts for r in part if r["fault"] != "healthy"})
    if failed:
        sys.exit(f"{device}: units {', '.join(failed)} did not calibrate or pass their "
                 "reference sweep; the spread would leave them out")
    joints = {}
    for r in rows:
        joints.setdefault(int(r["joint"]), []).append(r)
    units = len({r["seed"] for r in rows})
    table = []
    for joint in range(1, max(joints) + 1):
        got = joints.get(joint, [])
        rms = lambda key: math.sqrt(sum(float(r[key]) ** 2 for r in got) / len(got)) if got else 0.0
        table.append((joint, rms("gain_drift"), rms("offset_drift_deg"), len(got)))
    return units, table


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sweep", default="build/release/bin/quick_check_sweep")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--units", action="append", required=True,
                    help="DEVICE:FIRST-LAST, the healthy units (seeds) of one model")
    ap.add_argument("--output", required=True)
    a = ap.parse_args()
    command = recorded_command("tests/bench/check_spread_table.py", sys.argv[1:], a.sweep,
                               "--sweep")
    bodies, names = [], []
    for device, ident, units, table in measured_models(
            a.units, lambda d, f, l: measure(a.sweep, d, f, l, a.jobs)):
        names.append(ident)
        body = [f"// {device}: {units} healthy units; per joint, RMS of the gain drift and "
                "of the offset drift (deg); 0: never checked (unobservable).",
                f"constexpr CheckSpread {ident}Joints[] = {{"]
        for joint, gain, offset, n in table:
            body.append(f"    {{{gain:.4g}, {offset:.4g}}},  // joint {joint}, {n} checks")
        body += ["};", f'constexpr MeasuredCheckSpread {ident}{{"{device}", {len(table)}, '
                 f'{units}, "{command}", {ident}Joints}};']
        bodies.append(body)
    write_table(a.output, command, "estimator/measured_check_spread.hpp",
                "the quick check, the estimator, the plant or a device model", bodies,
                "MeasuredCheckSpread",
                "const MeasuredCheckSpread* measured_check_spread(std::string_view device, "
                "int joint_count)", names)

if __name__ == "__main__":
    main()
