#!/usr/bin/env python3
"""Writes estimator/measured_interval_prior.cpp: the intervals' error scale per device model.

Runs `gravitas calibrate --manufactured --trials N --format jsonl` (each seed its own unit) and
writes, per joint, the RMS error of the gain (relative) and of the offset (degrees) over the
converged units, and that RMS over the RMS of the run's own standard error (gain_se_deg_per_v,
offset_se_deg): the prior that estimator/interval_prior.hpp pools each run's interval with. The
errors and the run's standard errors do not depend on the prior, so the measurement does not
depend on the table it writes. Measure on units the coverage is not judged on
(tests/bench/interval_coverage.py).

    tests/bench/interval_prior_table.py [--gravitas build/release/bin/gravitas] [--jobs 2] \
        [--prior-dof 16] --units two-link:1001-1500 --units six-dof:1001-1060 \
        --output estimator/measured_interval_prior.cpp
"""
import argparse
import json
import math
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

from table_writer import measured_models, recorded_command, write_table


def calibrate(tool, device, first, count):
    out = subprocess.run([tool, "calibrate", "--device", device, "--manufactured", "--seed",
                          str(first), "--trials", str(count), "--format", "jsonl", "--quiet"],
                         check=True, capture_output=True, text=True).stdout
    return [json.loads(line) for line in out.splitlines() if line.strip()]


def rms(values):
    return math.sqrt(sum(v * v for v in values) / len(values)) if values else 0.0


def measure(tool, device, first, last, jobs):
    step = max(1, math.ceil((last - first + 1) / jobs))
    chunks = [(a, min(last, a + step - 1) - a + 1) for a in range(first, last + 1, step)]
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        parts = pool.map(lambda c: calibrate(tool, device, c[0], c[1]), chunks)
    rows = [r for part in parts for r in part]
    joints = {}
    for r in rows:
        joints.setdefault(int(r["joint"]), []).append(r)
    table = []
    for joint in range(1, max(joints) + 1):
        got = [r for r in joints.get(joint, []) if r["status"] == "converged"]
        entry = [joint, len(got)]
        for est, true, se, relative in (("gain_deg_per_v", "true_gain_deg_per_v",
                                         "gain_se_deg_per_v", True),
                                        ("offset_deg", "true_offset_deg", "offset_se_deg", False)):
            use = [r for r in got if r[est] is not None and r.get(se) is not None]
            scale = (lambda r: abs(r[true])) if relative else (lambda r: 1.0)
            errors = [(r[est] - r[true]) / scale(r) for r in use]
            ses = [r[se] / scale(r) for r in use]
            sigma0 = rms(errors)
            entry += [sigma0, sigma0 / rms(ses) if sigma0 > 0 else 1.0, len(use)]
        table.append(entry)
    return len({r["seed"] for r in rows}), table


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--gravitas", default="build/release/bin/gravitas")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--prior-dof", type=int, default=16,
                    help="the prior's weight in degrees of freedom (nu0)")
    ap.add_argument("--units", action="append", required=True,
                    help="DEVICE:FIRST-LAST, the manufactured units (seeds) of one model")
    ap.add_argument("--output", required=True)
    a = ap.parse_args()
    command = recorded_command("tests/bench/interval_prior_table.py", sys.argv[1:], a.gravitas,
                               "--gravitas")
    bodies, names = [], []
    for device, ident, units, table in measured_models(
            a.units, lambda d, f, l: measure(a.gravitas, d, f, l, a.jobs)):
        names.append(ident)
        body = [f"// {device}: {units} manufactured units; per joint, {{gain RMS error "
                "(fraction), its RMS over the run's standard error}, {offset RMS error (deg), "
                "the same}; 0: not converged on any (unobservable).",
                f"constexpr JointIntervalPrior {ident}Joints[] = {{"]
        for joint, n, g0, gc, gn, b0, bc, bn in table:
            body.append(f"    {{{{{g0:.4g}, {gc:.4g}}}, {{{b0:.4g}, {bc:.4g}}}}},  "
                        f"// joint {joint}, {gn} gains, {bn} offsets")
        body += ["};", f'constexpr MeasuredIntervalPrior {ident}{{"{device}", {len(table)}, '
                 f'{units}, {a.prior_dof}, "{command}", {ident}Joints}};']
        bodies.append(body)
    write_table(a.output, command, "estimator/interval_prior.hpp",
                "the estimator, the plant or a device model", bodies, "MeasuredIntervalPrior",
                "const MeasuredIntervalPrior* measured_interval_prior(std::string_view device, "
                "int joint_count)", names)

if __name__ == "__main__":
    main()
