"""A random-parameter soak of RotorTdb: parameter points drawn from the ranges of the FMU's own
modelDescription.xml, each run through the packaged FMU under fmpy, as a new user would.

Drawing a point (`draw`): every parameter with a range is a candidate, except the ones the soak
holds at their defaults on purpose (`HELD`: the initial position and velocity, the integrator
settings and the work bound being tested, the noise seed). A fair coin leaves each candidate at
its default; the others are drawn log-uniform where the range spans more than 100 times (and
starts above 0), uniform otherwise; Booleans are a fair coin of their own.

Running a point (`run_point`) ends in exactly one of these ways:
- `completed`: every communication step returned fmi2OK;
- `refused`: fmi2ExitInitializationMode returned fmi2Error (a relation between parameters the
  plant does not accept), with the FMU's message;
- `stopped`: a communication step returned fmi2Error at the work bound
  (max_steps_per_communication_step), with the FMU's message;
- `discarded`: a communication step returned fmi2Discard with fmi2Terminated because the error
  control needed a step below `min_step` (a step-size underflow), with the FMU's message: the
  integrator's other limit, met before the bound.
Anything else (another error, a discard without that message) is `other`, which the soak counts
as a failure. The work is counted in integrator steps (the output
`steps_in_communication_step`), not in wall time. One instance runs every point, fmi2Reset
between points, with the discard messages logged (`logStatusDiscard`).
"""
from __future__ import annotations

import math
import random
import re
from dataclasses import dataclass, field
from pathlib import Path

from .fmu import Unit, variables

BOUND = "max_steps_per_communication_step"
STEPS = "steps_in_communication_step"
# Held at their defaults: the start of the drop, the integrator settings and the bound under
# test, and the noise seed (no range).
HELD = frozenset({
    "initial_x", "initial_y", "initial_vx", "initial_vy",
    "rel_tol", "abs_tol", "max_step", "min_step", BOUND, "noise_seed",
})
# Spans wider than this are drawn log-uniform.
LOG_SPAN = 100.0


@dataclass
class Outcome:
    """How one point ended."""
    values: dict
    kind: str  # completed | refused | stopped | discarded | other
    message: str = ""
    simulated: float = 0.0  # simulated time reached [s]
    steps: int = 0  # integrator steps, accepted plus rejected
    most_in_one_step: int = 0  # most integrator steps in one communication step
    bound: int = 0  # max_steps_per_communication_step of the run
    messages: list = field(default_factory=list)

    @property
    def steps_per_second(self) -> float:
        return self.steps / self.simulated if self.simulated > 0 else 0.0


def _candidates(fmu: Path) -> list:
    return [v for v in variables(fmu).values()
            if v.causality == "parameter" and v.name not in HELD
            and (v.type == "Boolean" or (v.type == "Real" and v.min is not None and v.max is not None))]


def draw(fmu: Path, rng: random.Random) -> dict:
    """One parameter point: the drawn parameters only (the rest stay at the FMU's defaults)."""
    values = {}
    for v in _candidates(fmu):
        if rng.random() < 0.5:
            continue
        if v.type == "Boolean":
            values[v.name] = rng.random() < 0.5
            continue
        lo, hi = float(v.min), float(v.max)
        if lo > 0 and hi / lo > LOG_SPAN:
            values[v.name] = math.exp(rng.uniform(math.log(lo), math.log(hi)))
        else:
            values[v.name] = rng.uniform(lo, hi)
    return values


def sample(fmu: Path, seed: int, count: int) -> list[dict]:
    """`count` points from the fixed seed `seed`."""
    rng = random.Random(seed)
    return [draw(fmu, rng) for _ in range(count)]


class Soak:
    """One RotorTdb instance that runs points one after another (fmi2Reset between them)."""

    def __init__(self, fmu: Path):
        self.log: list = []
        self.unit = Unit(fmu, "soak", log=self.log)
        self.steps_vr = self.unit.vr(STEPS)

    def close(self):
        self.unit.free()

    def run_point(self, values: dict, stop: float, step: float) -> Outcome:
        from fmpy.fmi1 import FMICallException

        u = self.unit
        self.log.clear()
        out = Outcome(values=values, kind="other")
        u.fmu.setDebugLogging(True, ["logStatusDiscard"])
        u.setup(stop)
        u.fmu.enterInitializationMode()
        u.set_start_values(values)
        out.bound = u.get([BOUND])[BOUND]
        try:
            u.fmu.exitInitializationMode()
        except FMICallException:
            out.kind, out.message = "refused", self._message()
            u.reset()
            return out
        u.initialized = True
        n = round(stop / step)
        for k in range(n):
            t = k * step
            try:
                u.fmu.doStep(t, step)
                status = 0
            except FMICallException as e:
                status = e.status
            if status != 0:
                message = self._message()
                error = status == 3
                took = re.search(rf"took {BOUND} = (\d+) integrator steps", message)
                if error and took:
                    out.kind = "stopped"
                elif status == 2 and "step size underflow" in message:
                    out.kind = "discarded"
                out.message = message or f"fmi2DoStep returned status {status}"
                if took:
                    # The plant stops a communication step once it has tried the bound.
                    out.steps += int(took.group(1))
                    out.most_in_one_step = max(out.most_in_one_step, int(took.group(1)))
                break
            steps = u.fmu.getInteger([self.steps_vr])[0]
            out.steps += steps
            out.most_in_one_step = max(out.most_in_one_step, steps)
            out.simulated = (k + 1) * step
        else:
            out.kind = "completed"
        out.messages = list(self.log)
        u.reset()
        return out

    def _message(self) -> str:
        return self.log[-1].split(": ", 1)[-1] if self.log else ""


def _rss_mib() -> float:
    """The resident set size of this process now [MiB] (Linux; NaN elsewhere)."""
    try:
        with open("/proc/self/statm") as f:
            import os
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20
    except OSError:
        return math.nan


def _reason(o: Outcome) -> str:
    """What a refused or stopped point's message is about: the parameter refused, or the part
    of the state that limits the step."""
    if o.kind == "refused":
        m = re.search(r"`(\w+)`", o.message)
    elif o.kind == "stopped":
        m = re.search(r"and the (.+?) limits it", o.message)
    elif o.kind == "discarded":
        m = re.search(r"(step size underflow)", o.message)
    else:
        m = None
    return m.group(1) if m else o.message[:200]


def summary(outcomes: list[Outcome]) -> dict:
    """Counts per outcome, the most steps in one communication step, and the slowest point in
    steps per simulated second."""
    counts = {k: sum(o.kind == k for o in outcomes)
              for k in ("completed", "refused", "stopped", "discarded", "other")}
    completed = [o for o in outcomes if o.kind == "completed"]
    return {
        "counts": counts,
        "most_in_one_step": max((o.most_in_one_step for o in outcomes), default=0),
        "slowest": max(completed, key=lambda o: o.steps_per_second, default=None),
        "median": sorted(o.steps_per_second for o in completed)[len(completed) // 2] if completed else 0.0,
        "steps": sum(o.steps for o in outcomes),
    }


def main(argv=None) -> int:
    import argparse
    import json
    import time

    from tqdm import tqdm

    from .paths import FMU_DIR, PLANT_FMU

    ap = argparse.ArgumentParser(description="Random-parameter soak of RotorTdb through fmpy "
                                 "(touchdown.soak; the figures of docs/hardening.md).")
    ap.add_argument("--points", type=int, default=300)
    ap.add_argument("--seed", type=int, default=26)
    ap.add_argument("--stop", type=float, default=0.3, help="simulated time per point [s]")
    ap.add_argument("--step", type=float, default=1e-3, help="communication step [s]")
    ap.add_argument("--json", help="write every point's outcome here")
    args = ap.parse_args(argv)

    fmu = FMU_DIR / PLANT_FMU
    points = sample(fmu, args.seed, args.points)
    soak = Soak(fmu)
    rss_start = _rss_mib()
    rss = []
    outcomes = []
    began = time.process_time()
    try:
        for i, values in enumerate(tqdm(points, desc="soak", unit="point")):
            outcomes.append(soak.run_point(values, args.stop, args.step))
            if i == len(points) // 10:
                rss.append(_rss_mib())
    finally:
        soak.close()
    cpu = time.process_time() - began
    rss_end = _rss_mib()
    s = summary(outcomes)
    print(f"{len(points)} points (seed {args.seed}), {args.stop} s each at a {args.step} s communication step, "
          f"{cpu:.0f} s of CPU")
    print("outcomes: " + ", ".join(f"{k} {n}" for k, n in s["counts"].items()))
    print(f"most integrator steps in one communication step: {s['most_in_one_step']} "
          f"(bound {outcomes[0].bound if outcomes else '-'})")
    print(f"integrator steps in all: {s['steps']} ({cpu / max(s['steps'], 1) * 1e6:.2f} µs of CPU per step)")
    if s["slowest"] is not None:
        o = s["slowest"]
        print(f"completed points: median {s['median']:.3g} steps per simulated second; slowest "
              f"{o.steps_per_second:.3g} (most in one communication step {o.most_in_one_step}): "
              f"{json.dumps(o.values)}")
    stopped = [o.simulated for o in outcomes if o.kind == "stopped"]
    if stopped:
        print(f"stopped points stopped after {min(stopped):g} to {max(stopped):g} s simulated")
    for kind in ("refused", "stopped", "discarded", "other"):
        reasons: dict = {}
        for o in outcomes:
            if o.kind == kind:
                key = _reason(o)
                reasons[key] = reasons.get(key, 0) + 1
        for reason, n in sorted(reasons.items(), key=lambda kv: -kv[1]):
            print(f"  {kind} {n}x: {reason}")
    after_tenth = rss[0] if rss else rss_start
    print(f"resident set size: {rss_start:.1f} MiB at the start, {after_tenth:.1f} MiB after a tenth "
          f"of the points, {rss_end:.1f} MiB at the end")
    if args.json:
        with open(args.json, "w") as f:
            json.dump([{"kind": o.kind, "message": o.message, "steps": o.steps, "simulated": o.simulated,
                        "most_in_one_step": o.most_in_one_step, "values": o.values} for o in outcomes],
                      f, indent=1)
    return 1 if s["counts"]["other"] else 0
