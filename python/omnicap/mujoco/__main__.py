"""Command line: ``python -m omnicap.mujoco {stand,push,fig6,derive} [--json]``."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Optional, Sequence

import omnicap

from . import derive as derive_mod
from . import sim
from .planners import CONTROLLERS, REFERENCES
from .robot import Robot


def _dv(text: str) -> tuple[float, float]:
    try:
        vx, vy = (float(x) for x in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"`--dv`: expected VX,VY in m/s, got {text!r}") from None
    return vx, vy


def _print(result: dict, as_json: bool) -> None:
    if as_json:
        print(json.dumps(result, indent=2))
    else:
        for k, v in result.items():
            print(f"{k}: {v}")


def main(argv: Optional[Sequence[str]] = None) -> int:
    ap = argparse.ArgumentParser(prog="omnicap-mujoco", description=__doc__)
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("stand", help="stand in double support, no push")
    p.add_argument("--seconds", type=float, default=5.0)
    p.add_argument("--json", action="store_true")
    for name in ("push", "fig6"):
        p = sub.add_parser(name, help="push on the right foot" if name == "push" else "the paper's Fig. 6 push, scaled to the mass")
        if name == "push":
            p.add_argument("--dv", type=_dv, required=True, help="CoM velocity change VX,VY [m/s]")
        p.add_argument("--at", type=float, default=0.0, help="push time [s]")
        p.add_argument("--controller", choices=CONTROLLERS, default="exact")
        p.add_argument("--tau", type=float, default=0.32, help="conventional stepper's assumed step time [s]")
        p.add_argument("--reference", choices=REFERENCES, default="capture-point", help="omnicap's reference landing: the one-step capture point, or the nominal foothold (the paper's)")
        p.add_argument("--seconds", type=float, default=3.0, help="simulated time after the push [s]")
        p.add_argument("--render", metavar="DIR", default=None, help="write filmstrip.png and push.mp4 there (MUJOCO_GL=egl headless)")
        p.add_argument("--zero-step", choices=("disk", "capsule"), default=None, help="the analysis' zero-step set P0 (default: the derived configuration's)")
        p.add_argument("--cop-rings", type=int, default=1, metavar="R", help="extended model E1: CoP rings (default 1, the paper's)")
        p.add_argument("--cop-directions", type=int, default=1, metavar="K", help="extended model E1: CoP directions per ring (default 1, the paper's)")
        p.add_argument("--double-support", type=float, default=0.0, metavar="SECONDS", help="extended model E2: double-support time after each touchdown (default 0, the paper's; needs --zero-step capsule)")
        p.add_argument("--json", action="store_true")
    p = sub.add_parser("sweep", help="largest recoverable push per direction for each controller, and the LIPM's")
    p.add_argument("--directions", type=int, default=24)
    p.add_argument("--iterations", type=int, default=6, help="bisection steps per direction")
    p.add_argument("--controllers", default=",".join(CONTROLLERS), help="comma-separated subset")
    p.add_argument("--jobs", type=int, default=1, help="worker processes (the directions are split; results do not depend on it)")
    p.add_argument("--out", default="mujoco-sweep", help="directory for sweep.json and sweep.svg")
    p.add_argument("--json", action="store_true")
    p = sub.add_parser("derive", help="derive the configuration from the model and write the TOML")
    p.add_argument("--out", default=str(sim.CONFIG_TOML))
    p.add_argument("--json", action="store_true")
    a = ap.parse_args(argv)
    if getattr(a, "seconds", 1.0) <= 0:
        ap.error("`--seconds` must be positive")
    if a.cmd == "stand":
        _print(sim.stand(a.seconds, omnicap), a.json)
    elif a.cmd in ("push", "fig6"):
        try:
            cfg = sim.model_config(omnicap, a.zero_step, a.cop_rings, a.cop_directions, a.double_support)
        except (ValueError, TypeError) as e:
            ap.error(str(e))
        robot_mass = Robot().mass_kg
        dv = a.dv if a.cmd == "push" else sim.fig6_dv(robot_mass)
        r = sim.push(dv, omnicap, controller=a.controller, at_s=a.at, duration_s=a.seconds, tau_s=a.tau, render_dir=Path(a.render) if a.render else None, reference=a.reference, config=cfg)
        if a.cmd == "fig6":
            r["paper"] = {"support_exchanges_s": sim.PAPER_EXCHANGES_S, "predicted_steps": 2, "force_n": sim.PAPER_FORCE_N, "mass_kg": sim.PAPER_MASS_KG}
        _print(r, a.json)
    elif a.cmd == "sweep":
        if a.directions < 1 or a.iterations < 1 or a.jobs < 1:
            ap.error("`--directions`, `--iterations` and `--jobs` must be at least 1")
        ctls = tuple(c for c in a.controllers.split(",") if c)
        bad = [c for c in ctls if c not in CONTROLLERS]
        if bad:
            ap.error(f"`--controllers`: unknown {', '.join(bad)} (known: {', '.join(CONTROLLERS)})")
        r = sim.sweep(a.directions, omnicap, controllers=ctls, iters=a.iterations, jobs=a.jobs)
        out = Path(a.out)
        out.mkdir(parents=True, exist_ok=True)
        (out / "sweep.json").write_text(json.dumps(r, indent=2), encoding="utf-8")
        (out / "sweep.svg").write_text(sim.polar_svg(r), encoding="utf-8")
        _print(r, a.json)
    else:
        cfg, how = derive_mod.derive(Robot(), omnicap)
        with open(a.out, "w", encoding="utf-8") as f:
            f.write(cfg.to_toml())
        _print({"out": a.out, "config": cfg.to_toml(), "derivation": how}, a.json)
    return 0


if __name__ == "__main__":
    sys.exit(main())
