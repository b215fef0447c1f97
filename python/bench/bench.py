"""Speed targets of the Python package, medians of 5 runs.

1. ``Controller.decide`` from Python costs at most 3 us more than the Rust
   ``Controller::decide`` call: both decide the same random situations on
   one thread, timed alternately in chunks of 500 so that both see the same
   machine load; the overhead is the median over the runs of the per-call
   difference.
2. ``Controller.decide_batch`` of 100,000 random situations takes under
   0.5 s (on two cores).

Usage (after ``pip install ./python``)::

    python python/bench/bench.py [--db FILE] [--samples 20000] [--batch 100000] [--json]

Without ``--db`` it solves the ``nao-paper`` preset (M = 20). The random
situations follow ``omnicap bench query``: support foot anywhere in
[-1, 1]^2, the CoM above it, the ICP at r_cp in [w, r_cp,max) in any
direction, swing foot and reference in the landing fan, alternating sides.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import sys
import time
from typing import Any

import numpy as np

import omnicap


def random_situations(config: omnicap.Config, n: int, seed: int = 1) -> dict:
    """n random world-frame situations as (n, 2) arrays (see module docs)."""
    rng = np.random.default_rng(seed)
    r = config.robot
    omega0 = math.sqrt(r.gravity_mps2 / r.com_height_m)
    right = np.arange(n) % 2 == 0
    sgn = np.where(right, 1.0, -1.0)
    support = rng.uniform(-1.0, 1.0, (n, 2))
    r_cp = rng.uniform(r.foot_radius_m, config.analysis.icp_max_m, n)
    t_cp = rng.uniform(0.0, 2 * math.pi, n)
    t_lo, t_hi = math.radians(r.theta_f_min_deg), math.radians(r.theta_f_max_deg)

    def fan() -> np.ndarray:
        rr = rng.uniform(r.step_length_min_m, r.step_length_max_m, n)
        tt = rng.uniform(t_lo, t_hi, n)
        return support + np.stack([rr * np.cos(tt), sgn * rr * np.sin(tt)], axis=1)

    swing = fan()
    reference = fan()
    com_vel = np.stack([r_cp * np.cos(t_cp) * omega0, sgn * r_cp * np.sin(t_cp) * omega0], axis=1)
    return {
        "com": support.copy(),
        "com_vel": com_vel,
        "support_pos": support,
        "swing": swing,
        "reference": reference,
        "support": np.where(right, "right", "left"),
    }


def per_call_us(ctl: omnicap.Controller, s: dict, chunk: int = 500) -> tuple[float, float]:
    """Mean cost of one ``ctl.decide`` call from Python (tuple arguments)
    and of one Rust ``Controller::decide`` on the same rows, us. The two
    are timed alternately on chunks of ``chunk`` rows, so that both see the
    same machine load."""
    n = len(s["com"])
    rows: list[tuple[Any, ...]] = [
        (tuple(a), tuple(b), str(side), tuple(c), tuple(d), tuple(e))
        for a, b, side, c, d, e in zip(
            s["com"], s["com_vel"], s["support"], s["support_pos"], s["swing"], s["reference"]
        )
    ]
    decide = ctl.decide
    py_s = rust_s = 0.0
    for lo in range(0, n, chunk):
        hi = min(lo + chunk, n)
        rust_s += ctl._rust_decide_seconds(
            s["com"][lo:hi], s["com_vel"][lo:hi], s["support_pos"][lo:hi], s["swing"][lo:hi],
            s["reference"][lo:hi], s["support"][lo:hi],
        )
        start = time.perf_counter()
        for com, vel, side, pos, sw, ref in rows[lo:hi]:
            decide(com, vel, side, pos, swing=sw, reference=ref)
        py_s += time.perf_counter() - start
    return py_s / n * 1e6, rust_s / n * 1e6


def batch_s(ctl: omnicap.Controller, s: dict) -> float:
    start = time.perf_counter()
    ctl.decide_batch(
        s["com"], s["com_vel"], s["support_pos"], s["swing"], s["reference"], support=s["support"]
    )
    return time.perf_counter() - start


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--db", help="database file (default: solve the nao-paper preset)")
    ap.add_argument("--samples", type=int, default=20000, help="situations per decide run")
    ap.add_argument("--batch", type=int, default=100000, help="situations per decide_batch run")
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()

    db = omnicap.Database.load(args.db) if args.db else omnicap.solve(omnicap.Config.preset("nao-paper"))
    ctl = omnicap.Controller(db)
    single = random_situations(db.config, args.samples, seed=1)
    batch = random_situations(db.config, args.batch, seed=2)
    per_call_us(ctl, random_situations(db.config, 1000, seed=3))  # warm-up
    py_us, rust_us, batch_times = [], [], []
    for _ in range(args.runs):
        p, r = per_call_us(ctl, single)
        py_us.append(p)
        rust_us.append(r)
        batch_times.append(batch_s(ctl, batch))
    report = {
        "runs": args.runs,
        "load_average_1min": os.getloadavg()[0],
        "cpus": os.cpu_count(),
        "grid": db.grid,
        "decide": {
            "samples": args.samples,
            "python_us_median": statistics.median(py_us),
            "rust_us_median": statistics.median(rust_us),
            "overhead_us_median": statistics.median(p - r for p, r in zip(py_us, rust_us)),
            "target_overhead_us": 3.0,
        },
        "decide_batch": {
            "situations": args.batch,
            "seconds_median": statistics.median(batch_times),
            "seconds_all": batch_times,
            "target_s": 0.5,
        },
    }
    report["decide"]["ok"] = report["decide"]["overhead_us_median"] <= 3.0
    report["decide_batch"]["ok"] = report["decide_batch"]["seconds_median"] < 0.5
    if args.json:
        print(json.dumps(report, indent=2))
    else:
        d, b = report["decide"], report["decide_batch"]
        print(
            f"decide: Python {d['python_us_median']:.2f} us, Rust {d['rust_us_median']:.2f} us, "
            f"overhead {d['overhead_us_median']:.2f} us (target <= 3 us) "
            f"{'ok' if d['ok'] else 'MISSED'}"
        )
        print(
            f"decide_batch({b['situations']}): {b['seconds_median']:.3f} s median of {args.runs} "
            f"(target < 0.5 s) {'ok' if b['ok'] else 'MISSED'}"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
