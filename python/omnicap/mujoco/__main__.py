"""Command line: ``python -m omnicap.mujoco {check,stand,push,fig6,sweep,derive} [--model PATH.xml]
[--robot PATH.toml] [--config PATH.toml] [--json]``.

Every argument is checked before anything runs (a bad one exits with status 2
and a message naming it); values may be negative (``push --dv -0.2,0.1``).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import tempfile
import time
from pathlib import Path
from typing import Optional, Sequence

import omnicap

from . import derive as derive_mod
from . import sim
from .description import RobotModelError
from .planners import CONTROLLERS, REFERENCES

COMMANDS = ("check", "stand", "push", "fig6", "sweep", "compare-feet", "derive")
HELP_TEXT = """omnicap on a multibody biped in MuJoCo.

commands:
  check         print the robot description read from the model and every warning
  stand         stand in double support, no push
  push          push the robot standing on its right foot
  fig6          the paper's Fig. 6 push, scaled to the mass
  sweep         largest recoverable push per direction, per controller, and the LIPM's
  compare-feet  the sole model against the disk: two sweeps' sweep.json
  derive        derive the omnicap configuration from the model and write the TOML

every command but compare-feet takes --model PATH.xml (default: the in-house humanoid),
--robot PATH.toml (the robot description's overrides, see docs/mujoco/README.md)
and, except check and derive, --config PATH.toml (default: derived from the
model and cached per model file in the omnicap cache directory); push, fig6,
sweep and derive take --foot sole|disk (the foot model: the sole rectangle
measured from the model, or its inscribed disk, the paper's)."""

# the longest run accepted (``--seconds``, ``--at``), as omnicap's LIPM simulator [s]
MAX_SECONDS = sim.MAX_RUN_S
MAX_DIRECTIONS = 360
MAX_ITERATIONS = 20
# options whose value may start with '-' (joined to their value before parsing, so
# that argparse does not take "-0.2,0.1" for an option)
_VALUE_OPTIONS = ("--dv", "--at", "--seconds", "--tau", "--double-support", "--cop-rings", "--cop-directions", "--directions", "--iterations", "--jobs")


def _dv(text: str) -> tuple[float, float]:
    try:
        vx, vy = (float(x) for x in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected VX,VY in m/s, got {text!r}") from None
    if not (math.isfinite(vx) and math.isfinite(vy)):
        raise argparse.ArgumentTypeError(f"VX,VY must be finite, got {text!r}")
    if math.hypot(vx, vy) > sim.DV_MAX_MPS:
        raise argparse.ArgumentTypeError(f"|dv| = {math.hypot(vx, vy):.4g} m/s is beyond the {sim.DV_MAX_MPS} m/s this simulation accepts (a 1 ms push of over 200 g on the robot)")
    return vx, vy


def _seconds(lo_open: bool, lo: float = 0.0, hi: float = MAX_SECONDS):
    """An argparse type: a finite number of seconds in (lo, hi] or [lo, hi]."""

    def parse(text: str) -> float:
        try:
            x = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number of seconds, got {text!r}") from None
        ok = math.isfinite(x) and (x > lo if lo_open else x >= lo) and x <= hi
        if not ok:
            raise argparse.ArgumentTypeError(f"must be finite, {'>' if lo_open else '>='} {lo:g} and <= {hi:g} s, got {text!r}")
        return x

    return parse


def _int_in(lo: int, hi: int):
    def parse(text: str) -> int:
        try:
            x = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
        if not lo <= x <= hi:
            raise argparse.ArgumentTypeError(f"must lie in {lo}..={hi}, got {x}")
        return x

    return parse


def writable_dir(path: Path) -> Optional[str]:
    """Why ``path`` cannot be the output directory (created here if missing), or None."""
    if str(path) == "":
        return "the path is empty"
    if path.exists() and not path.is_dir():
        return f"{path} exists and is not a directory"
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        return f"cannot create {path}: {e.strerror or e}"
    try:
        with tempfile.TemporaryFile(dir=path):
            pass
    except OSError as e:
        return f"{path} is not writable: {e.strerror or e}"
    return None


def render_check(model=None, robot=None) -> Optional[str]:
    """Why offscreen rendering cannot work in this process, or None."""
    import mujoco

    try:
        r = mujoco.Renderer(sim.make_robot(model, robot).model, 8, 8)
        r.close()
    except Exception as e:  # mujoco.FatalError without an OpenGL context, among others
        return f"offscreen rendering is not available ({e}); set MUJOCO_GL=egl (headless) or MUJOCO_GL=glfw"
    return None


def _join_values(argv: list[str]) -> list[str]:
    out: list[str] = []
    i = 0
    while i < len(argv):
        if argv[i] in _VALUE_OPTIONS and i + 1 < len(argv):
            out.append(f"{argv[i]}={argv[i + 1]}")
            i += 2
        else:
            out.append(argv[i])
            i += 1
    return out


def _fmt(v) -> str:
    if isinstance(v, float):
        return f"{v:.4g}"
    if isinstance(v, list):
        return "[" + ", ".join(_fmt(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k}: {_fmt(x)}" for k, x in v.items()) + "}"
    return str(v)


def _print(result: dict, as_json: bool) -> None:
    if as_json:
        print(json.dumps(result, indent=2))
    else:
        for k, v in result.items():
            print(f"{k}: {_fmt(v)}")


def sweep_text(r: dict) -> str:
    """The sweep as a human-readable table and summary."""
    lines = [f"sweep of {r['directions']} directions, controllers {', '.join(r['controllers'])}, pushed at {', '.join(r['push_points'])}; {r['elapsed_s'] / 60:.1f} min ({r['jobs']} jobs, {r['cpu_s'] / 60:.1f} CPU min)"]
    for at in r["push_points"]:
        lines.append(f"largest recovered |dv| (m/s), push at {at} (* not monotone: a larger scanned push was recovered):")
        head = "  dir(deg) " + " ".join(f"{c:>13s}" for c in r["controllers"]) + " " + " ".join(f"{'LIPM ' + c:>18s}" for c in r["controllers"] if c != "none")
        lines.append(head)
        for row in r["rows"]:
            cells = []
            for c in r["controllers"]:
                h = row["humanoid"][at][c]
                cells.append(f"{h['max_dv_mps']:12.3f}{'*' if not h['monotonic'] else ' '}")
            lipm = [f"{row['lipm'][c]['max_dv_mps']:18.3f}" for c in r["controllers"] if c != "none"]
            lines.append(f"  {row['direction_deg']:8.1f} " + " ".join(cells) + " " + " ".join(lipm))
        s = r["summary"][at]
        lines.append("  mean: " + ", ".join(f"{c} {v:.3f}" for c, v in s["mean_max_dv_mps"].items()))
        for k, v in s.items():
            if k != "mean_max_dv_mps":
                lines.append(f"  {k}: {_fmt(v)}")
    if "lipm_mean_max_dv_mps" in r["summary"]:
        lines.append("LIPM mean: " + ", ".join(f"{c} {v:.3f}" for c, v in r["summary"]["lipm_mean_max_dv_mps"].items()))
    return "\n".join(lines)


def main(argv: Optional[Sequence[str]] = None) -> int:
    argv = _join_values(list(sys.argv[1:] if argv is None else argv))
    ap = argparse.ArgumentParser(prog="omnicap-mujoco", description=HELP_TEXT, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True, metavar="{" + ",".join(COMMANDS) + "}")

    def model_args(p: argparse.ArgumentParser, config: bool = True) -> None:
        p.add_argument("--model", metavar="PATH.xml", default=None, help="the biped's MJCF (default: the in-house humanoid)")
        p.add_argument("--robot", metavar="PATH.toml", default=None, help="the robot description's overrides (docs/mujoco/README.md)")
        if config:
            p.add_argument("--config", metavar="PATH.toml", default=None, help="the omnicap configuration (default: derived from the model, cached per model file)")

    def foot_arg(p: argparse.ArgumentParser, default: Optional[str] = None) -> None:
        p.add_argument(
            "--foot",
            choices=sim.FEET,
            default=default,
            help="the foot model: the sole rectangle measured from the model, or the disk inscribed in it (the paper's)" + ("" if default else "; default: the configuration's"),
        )

    p = sub.add_parser("check", help="print the robot description read from the model and every warning")
    model_args(p, config=False)
    p.add_argument("--json", action="store_true")
    p = sub.add_parser("stand", help="stand in double support, no push")
    model_args(p)
    p.add_argument("--seconds", type=_seconds(True), default=5.0, help=f"simulated time [s], at most {MAX_SECONDS:g}")
    p.add_argument("--json", action="store_true")
    for name in ("push", "fig6"):
        p = sub.add_parser(name, help="push on the right foot" if name == "push" else "the paper's Fig. 6 push, scaled to the mass")
        model_args(p)
        if name == "push":
            p.add_argument("--dv", type=_dv, required=True, help=f"CoM velocity change VX,VY [m/s], |dv| at most {sim.DV_MAX_MPS}")
        p.add_argument("--at", type=_seconds(False), default=0.0, help=f"push time [s], 0..{MAX_SECONDS:g}")
        p.add_argument("--push-at", choices=sim.PUSH_POINTS, default="torso", help="where the push acts: the torso (default, where real pushes land) or the whole-body CoM (the LIPM's push, no angular momentum)")
        p.add_argument("--controller", choices=CONTROLLERS, default="exact")
        p.add_argument("--tau", type=_seconds(True), default=0.32, help="conventional stepper's assumed step time, where its search for the consistent step time starts [s]")
        p.add_argument("--reference", choices=REFERENCES, default="capture-point", help="omnicap's reference landing: the one-step capture point, or the nominal foothold (the paper's)")
        p.add_argument("--seconds", type=_seconds(True), default=3.0, help=f"simulated time after the push [s], extended until at rest (up to {sim.REST_CAP_S:g} s more); at most {MAX_SECONDS:g}")
        p.add_argument("--render", metavar="DIR", default=None, help="write filmstrip.png and push.mp4 there (MUJOCO_GL=egl headless)")
        p.add_argument("--zero-step", choices=("disk", "capsule"), default=None, help="the analysis' zero-step set P0 (default: the derived configuration's)")
        p.add_argument("--cop-rings", type=_int_in(1, 64), default=1, metavar="R", help="extended model E1: CoP rings (default 1, the paper's)")
        p.add_argument("--cop-directions", type=_int_in(1, 256), default=1, metavar="K", help="extended model E1: CoP directions per ring (default 1, the paper's)")
        p.add_argument("--double-support", type=_seconds(False, hi=10.0), default=0.0, metavar="SECONDS", help="extended model E2: double-support time after each touchdown (default 0, the paper's; needs --zero-step capsule)")
        foot_arg(p)
        p.add_argument("--json", action="store_true")
    p = sub.add_parser("sweep", help="largest recoverable push per direction for each controller and push point, and the LIPM's")
    model_args(p)
    p.add_argument("--directions", type=_int_in(1, MAX_DIRECTIONS), default=24)
    p.add_argument("--iterations", type=_int_in(0, MAX_ITERATIONS), default=3, help="bisection steps per direction after the 0.05 m/s scan")
    p.add_argument("--controllers", default=",".join(CONTROLLERS), help="comma-separated subset")
    p.add_argument("--push-at", default=",".join(sim.PUSH_POINTS), help="comma-separated push points (torso, com)")
    p.add_argument("--jobs", type=_int_in(1, 1024), default=1, help="worker processes, at most the directions and the cores (the directions are split; results do not depend on it)")
    p.add_argument("--seconds", type=_seconds(True, hi=60.0), default=1.0, help=f"simulated time after each push [s], extended until at rest (up to {sim.REST_CAP_S:g} s more)")
    p.add_argument("--out", default="mujoco-sweep", help="directory for sweep.json and sweep.svg (checked before the sweep)")
    foot_arg(p)
    p.add_argument("--json", action="store_true")
    p = sub.add_parser("compare-feet", help="the sole model against the disk, from a --foot sole and a --foot disk sweep's sweep.json")
    p.add_argument("sole", metavar="SOLE.json", help="sweep.json of `sweep --foot sole` (exact and none among its controllers)")
    p.add_argument("disk", metavar="DISK.json", help="sweep.json of `sweep --foot disk` on the same directions and push points")
    p.add_argument("--json", action="store_true")
    p = sub.add_parser("derive", help="derive the configuration from the model and write the TOML")
    model_args(p, config=False)
    p.add_argument("--out", default=None, help="where to write the TOML (default ./humanoid.toml for the in-house humanoid, else ./<model file's stem>.toml; the package's own is model/humanoid.toml)")
    foot_arg(p, "sole")
    p.add_argument("--json", action="store_true")
    a = ap.parse_args(argv)
    for opt in ("model", "robot", "config"):
        path = getattr(a, opt, None)
        if path is not None and not Path(path).is_file():
            ap.error(f"`--{opt}`: {path} is not a file")
    try:
        return _run(ap, a)
    except RobotModelError as e:
        print(f"omnicap-mujoco: error: {e}", file=sys.stderr)
        return 2


def _run(ap: argparse.ArgumentParser, a: argparse.Namespace) -> int:
    model, robot = getattr(a, "model", None), getattr(a, "robot", None)
    config = getattr(a, "config", None)
    if a.cmd == "check":
        from .description import load

        desc = load(model if model is not None else sim.HUMANOID_XML, robot)
        summary = desc.summary()
        if a.json:
            print(json.dumps(summary, indent=2))
        else:
            for k, v in summary.items():
                if k == "legs":
                    for side, leg in v.items():
                        print(f"{side} leg:")
                        for kk, vv in leg.items():
                            print(f"  {kk}: {_fmt(vv)}")
                elif k == "warnings":
                    print(f"warnings ({len(v)}):" if v else "warnings: none")
                    for w in v:
                        print(f"  - {w}")
                else:
                    print(f"{k}: {_fmt(v)}")
        return 0
    if a.cmd == "compare-feet":
        runs = []
        for opt in ("sole", "disk"):
            path = Path(getattr(a, opt))
            try:
                runs.append(json.loads(path.read_text(encoding="utf-8")))
            except (OSError, ValueError) as e:
                ap.error(f"`{opt.upper()}.json`: cannot read {path} as a sweep's JSON: {e}")
        try:
            c = sim.compare_feet(omnicap, *runs)
        except (KeyError, TypeError) as e:
            ap.error(f"not a sweep's JSON: no {e}")
        except ValueError as e:
            ap.error(str(e))
        print(json.dumps(c, indent=2) if a.json else sim.compare_feet_markdown(c))
        return 0
    if a.cmd == "stand":
        _print(sim.stand(a.seconds, omnicap, model=model, robot=robot, config=config), a.json)
    elif a.cmd in ("push", "fig6"):
        try:
            cfg = sim.model_config(omnicap, a.zero_step, a.cop_rings, a.cop_directions, a.double_support, model=model, robot=robot, config=config, foot=a.foot)
        except (ValueError, TypeError) as e:
            ap.error(str(e))
        render = None
        if a.render is not None:
            why = writable_dir(Path(a.render)) if a.render else "the path is empty"
            why = why or render_check(model, robot)
            if why is not None:
                ap.error(f"`--render`: {why}")
            render = Path(a.render)
        robot_mass = sim.make_robot(model, robot).mass_kg
        dv = a.dv if a.cmd == "push" else sim.fig6_dv(robot_mass)
        r = sim.push(dv, omnicap, controller=a.controller, at_s=a.at, duration_s=a.seconds, tau_s=a.tau, render_dir=render, reference=a.reference, config=cfg, push_at=a.push_at, model=model, robot=robot)
        if a.cmd == "fig6":
            r["paper"] = {"support_exchanges_s": sim.PAPER_EXCHANGES_S, "predicted_steps": 2, "force_n": sim.PAPER_FORCE_N, "mass_kg": sim.PAPER_MASS_KG}
        _print(r, a.json)
    elif a.cmd == "sweep":
        ctls = [c for c in a.controllers.split(",") if c]
        bad = [c for c in ctls if c not in CONTROLLERS]
        if bad or not ctls or len(set(ctls)) != len(ctls):
            ap.error(f"`--controllers`: expected distinct names among {', '.join(CONTROLLERS)}, got {a.controllers!r}")
        pts = [x for x in a.push_at.split(",") if x]
        if not pts or any(x not in sim.PUSH_POINTS for x in pts) or len(set(pts)) != len(pts):
            ap.error(f"`--push-at`: expected distinct points among {', '.join(sim.PUSH_POINTS)}, got {a.push_at!r}")
        out = Path(a.out)
        why = writable_dir(out) if a.out else "the path is empty"
        if why is not None:
            ap.error(f"`--out`: {why}")
        jobs = sim.sweep_jobs(a.jobs, a.directions)
        t0 = time.perf_counter()
        print(f"sweep: {a.directions} directions x {len(ctls)} controllers x {len(pts)} push points on {jobs} process(es); each direction is about {len(ctls) * len(pts) * (16 + a.iterations)} runs", file=sys.stderr, flush=True)

        partial: list = []

        def progress(done: int, total: int, row: dict) -> None:
            # what is done so far survives an interrupted sweep
            partial.append(row)
            (out / "sweep.partial.json").write_text(json.dumps({"rows": sorted(partial, key=lambda r: r["direction_deg"])}, indent=1), encoding="utf-8")
            el = time.perf_counter() - t0
            left = el / done * (total - done)
            print(f"  direction {row['direction_deg']:.0f} deg done ({done}/{total}), {el / 60:.1f} min elapsed, about {left / 60:.1f} min left", file=sys.stderr, flush=True)

        r = sim.sweep(a.directions, omnicap, controllers=tuple(ctls), iters=a.iterations, jobs=jobs, duration_s=a.seconds, push_points=tuple(pts), progress=progress, model=model, robot=robot, config=config, foot=a.foot)
        (out / "sweep.json").write_text(json.dumps(r, indent=2), encoding="utf-8")
        (out / "sweep.svg").write_text(sim.polar_svg(r), encoding="utf-8")
        (out / "sweep.partial.json").unlink(missing_ok=True)
        print(f"wrote {out / 'sweep.json'} and {out / 'sweep.svg'}", file=sys.stderr)
        if a.json:
            print(json.dumps(r, indent=2))
        else:
            print(sweep_text(r))
    else:
        if a.out is None:
            a.out = "humanoid.toml" if model is None else f"{Path(model).stem}.toml"
        out = Path(a.out)
        why = "the path is empty" if not a.out else (f"{out} is a directory" if out.is_dir() else writable_dir(out.parent))
        if why is None:
            try:
                with open(out, "a", encoding="utf-8"):
                    pass
            except OSError as e:
                why = f"cannot write {out}: {e.strerror or e}"
        if why is not None:
            ap.error(f"`--out`: {why}")
        cfg, how = derive_mod.derive(sim.make_robot(model, robot), omnicap, foot=a.foot)
        with open(out, "w", encoding="utf-8") as f:
            f.write(cfg.to_toml())
        print(f"wrote {out.resolve()}", file=sys.stderr)
        _print({"out": str(out.resolve()), "config": cfg.to_toml(), "derivation": how}, a.json)
    return 0


if __name__ == "__main__":
    sys.exit(main())
