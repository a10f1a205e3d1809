"""Full rub against the other responses: RotorTdb alone under fmpy, as a user runs it.

    touchdown-bench fullrub OUT.json [--quick]

The reference machine (scenario pendulum_reference) simulated for 0.6 s with a communication
point every 1 ms and the outputs read at each, at four points of the example study: its
pendulum response (friction 0.1, unbalance 1 um), a bouncing response (0.1, 10 um) and the
full-rub corner (friction 0.4 and 0.8, unbalance 100 um), each with `implicit_slip` true (the
default) and false (every integrator step explicit). The CPU time of a run is this process's
`time.process_time()` over instantiation to termination (the FMU runs in this process), the
best of a few repetitions. The ratios are against the pendulum and bouncing responses of the
same run.
"""
from __future__ import annotations

import json
import time
from pathlib import Path

from ..fmu import Unit
from ..paths import FMU_DIR, PLANT_FMU
from ..scenarios import load_scenario

STOP = 0.6
STEP = 1e-3
CASES = [
    ("pendulum", 0.1, 1e-6),
    ("bouncing", 0.1, 1e-5),
    ("full rub, friction 0.4", 0.4, 1e-4),
    ("full rub, friction 0.8", 0.8, 1e-4),
]
READ = ["x", "y", "orbit_truth", "contact_force", "inner_race_speed"]


def one(unit: Unit, values: dict) -> tuple[float, int]:
    """One run through `unit` (reset after it); CPU seconds and the orbit truth at its end."""
    c0 = time.process_time()
    unit.set_start_values(values)
    unit.setup(STOP)
    unit.initialize()
    n = round(STOP / STEP)
    for i in range(n):
        unit.fmu.doStep(currentCommunicationPoint=i * STEP, communicationStepSize=STEP)
        out = unit.get(READ)
    unit.terminate()
    cpu = time.process_time() - c0
    unit.reset()
    return cpu, int(out["orbit_truth"])


def run(out_path: Path, quick: bool) -> int:
    base, _ = load_scenario("pendulum_reference")
    repeats = 1 if quick else 3
    unit = Unit(FMU_DIR / PLANT_FMU, "plant")
    rows = []
    try:
        for name, mu, e in CASES:
            for implicit in (True, False):
                values = {**base, "friction_coefficient": mu, "unbalance": e, "implicit_slip": implicit}
                runs = [one(unit, values) for _ in range(repeats)]
                cpu = min(r[0] for r in runs)
                rows.append({"case": name, "friction_coefficient": mu, "unbalance": e,
                             "implicit_slip": implicit, "cpu_s": cpu, "cpu_per_sim_s": cpu / STOP,
                             "final_truth": runs[0][1]})
                print(f"fullrub: {name}, implicit_slip {implicit}: {cpu * 1e3:.1f} ms CPU", flush=True)
    finally:
        unit.free()
    out_path.write_text(json.dumps({"stop_time": STOP, "step": STEP, "repeats": repeats, "rows": rows}, indent=1))
    return 0
