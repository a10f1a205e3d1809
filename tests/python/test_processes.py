"""fmpy in several processes at once gives results identical, bit for bit, to the same runs made
one after the other in this process: the FMUs keep no global state and depend on nothing but
their inputs, parameters and seed."""
from __future__ import annotations

import json
import multiprocessing as mp

import numpy as np
from fmpy import simulate_fmu

from touchdown.paths import FMU_DIR, SCENARIOS

PLANT = str(FMU_DIR / "RotorTdb.fmu")
IDENT = str(FMU_DIR / "OrbitIdentifier.fmu")
STOP = 0.1


def _plant_run(job: tuple[str, int]) -> dict[str, bytes]:
    scenario, seed = job
    start = json.loads((SCENARIOS / f"{scenario}.json").read_text())
    start.update({"sensor_noise_std": 2e-6, "noise_seed": seed})
    r = simulate_fmu(PLANT, stop_time=STOP, output_interval=1e-4, start_values=start,
                     output=["x", "y", "contact_force", "speed", "orbit_truth"])
    return {name: r[name].tobytes() for name in r.dtype.names}


def _ident_run(freq: float) -> dict[str, bytes]:
    fs = 10e3
    t = np.arange(0, STOP, 1 / fs)
    c = 2.5e-4
    signals = np.array(list(zip(t, c * np.cos(2 * np.pi * freq * t), c * np.sin(2 * np.pi * freq * t))),
                       dtype=[("time", np.float64), ("x", np.float64), ("y", np.float64)])
    r = simulate_fmu(IDENT, stop_time=STOP, output_interval=1 / fs, input=signals,
                     output=["orbit_class", "whirl_frequency", "mean_radius_ratio", "analyses"])
    return {name: r[name].tobytes() for name in r.dtype.names}


PLANT_JOBS = [("pendulum_reference", 1), ("full_rub_seized_race", 2), ("bouncing_unbalanced", 3),
              ("pendulum_reference", 4)]
IDENT_JOBS = [-400.0, -150.0, 150.0, 400.0]


def test_plant_runs_in_several_processes_match_serial_runs():
    serial = [_plant_run(j) for j in PLANT_JOBS]
    with mp.get_context("spawn").Pool(3) as pool:
        parallel = pool.map(_plant_run, PLANT_JOBS)
    assert parallel == serial
    # The seeds differ, so the runs do: the comparison is not vacuous.
    assert serial[0]["x"] != serial[3]["x"]


def test_identifier_runs_in_several_processes_match_serial_runs():
    serial = [_ident_run(f) for f in IDENT_JOBS]
    with mp.get_context("spawn").Pool(3) as pool:
        parallel = pool.map(_ident_run, IDENT_JOBS)
    assert parallel == serial
    assert serial[0]["whirl_frequency"] != serial[3]["whirl_frequency"]
