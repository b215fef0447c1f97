"""Random world-frame situations for the controller tests."""

from __future__ import annotations

import math

import numpy as np

import omnicap


def random_situations(config: omnicap.Config, n: int, seed: int) -> dict:
    """n situations as arrays: support foot anywhere in [-1, 1]^2 on
    alternating sides, ICP radius from 0 (balanced) past r_cp,max
    (outside the domain) in any direction, swing foot and reference in
    and around the landing fan; a few rows have a NaN (invalid input)."""
    rng = np.random.default_rng(seed)
    r = config.robot
    omega0 = math.sqrt(r.gravity_mps2 / r.com_height_m)
    right = rng.random(n) < 0.5
    sgn = np.where(right, 1.0, -1.0)
    support = rng.uniform(-1.0, 1.0, (n, 2))
    com = support + rng.uniform(-0.03, 0.03, (n, 2))
    r_cp = rng.uniform(0.0, 1.1 * config.analysis.icp_max_m, n)
    t_cp = rng.uniform(0.0, 2 * math.pi, n)
    icp = support + np.stack([r_cp * np.cos(t_cp), r_cp * np.sin(t_cp)], axis=1)
    com_vel = (icp - com) * omega0

    def fan() -> np.ndarray:
        rr = rng.uniform(0.8 * r.step_length_min_m, 1.1 * r.step_length_max_m, n)
        tt = np.radians(rng.uniform(r.theta_f_min_deg - 10, r.theta_f_max_deg + 10, n))
        return support + np.stack([rr * np.cos(tt), sgn * rr * np.sin(tt)], axis=1)

    swing, reference = fan(), fan()
    if n >= 20:
        com_vel[7, 1] = np.nan
        swing[13, 0] = np.inf
    return {
        "com": com,
        "com_vel": com_vel,
        "support_pos": support,
        "swing": swing,
        "reference": reference,
        "support": np.where(right, "right", "left"),
    }


def row(s: dict, i: int) -> dict:
    """Row i as keyword arguments of Controller.decide."""
    return {
        "com": tuple(s["com"][i]),
        "com_vel": tuple(s["com_vel"][i]),
        "support": str(s["support"][i]),
        "support_pos": tuple(s["support_pos"][i]),
        "swing": tuple(s["swing"][i]),
        "reference": tuple(s["reference"][i]),
    }
