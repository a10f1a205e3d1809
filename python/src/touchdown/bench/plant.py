"""Plant benchmark: the Rust plant against the SciPy solve_ivp port of the same equations.

    touchdown-bench plant RUST_BENCH_BINARY OUT.json [--quick]

Runs the Rust `reference_compare` bench binary of crate rotor-dynamics (comparison run,
real-time factor per scenario, the dense output against stepping to every point per scenario,
the cost of reading the outputs, stiffness and simulated-time sweeps), then
touchdown.reference.rotor_scipy on the same scenario, time span, output grid and tolerances with
RK45 and LSODA (and, in the full mode, DOP853 and BDF), and the agreement of the
trajectories over the first impacts.
"""
from __future__ import annotations

import json
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

from ..reference import rotor_scipy as rs

SCENARIO = "pendulum_reference"
DT_OUT = 1e-4  # the co-simulation's default communication step


def agreement(t, rust, py, clearance, pen) -> dict:
    """Position difference over time; the first impacts; when the two part."""
    d = np.hypot(rust[:, 1] - py[:, 0], rust[:, 2] - py[:, 1]) / clearance
    contact = pen > 0
    onsets = np.flatnonzero(contact[1:] & ~contact[:-1]) + 1
    ends = np.flatnonzero(~contact[1:] & contact[:-1]) + 1
    first3_end = float(t[ends[2]]) if len(ends) >= 3 else float(t[-1])
    upto = t <= first3_end
    beyond = np.flatnonzero(d > 0.01)
    return {
        "first_impact_s": float(t[onsets[0]]) if len(onsets) else None,
        "impacts_in_run": int(len(onsets)),
        "first_three_impacts_end_s": first3_end,
        "max_d_over_first_three_impacts": float(d[upto].max()),
        "max_d_speed_rel_over_first_three_impacts": float(
            (np.abs(rust[upto, 5] - py[upto, 5]) / np.abs(rust[upto, 5])).max()),
        "time_d_exceeds_1pct_s": float(t[beyond[0]]) if len(beyond) else None,
        "max_d_whole_run": float(d.max()),
        "d_series": d[:: max(1, len(d) // 400)].tolist(),
        "t_series": t[:: max(1, len(d) // 400)].tolist(),
    }


def run(rust_bin: str, out_path: Path, quick: bool) -> int:
    t_cmp = 0.1 if quick else 1.0
    stiff = [2e9, 6e9, 2e10, 6e10, 2e11, 6e11]
    times = [0.1, 0.3, 1.0] + ([] if quick else [3.0])
    with tempfile.TemporaryDirectory() as tmp:
        rj = Path(tmp) / "plant.json"
        subprocess.run([rust_bin, str(rj), SCENARIO, repr(t_cmp), repr(DT_OUT),
                        ",".join(map(repr, stiff)), ",".join(map(repr, times)), "5" if quick else "15"],
                       check=True)
        rust = json.loads(rj.read_text())
    cmp_ = rust.pop("compare")
    traj = np.array(cmp_.pop("trajectory"))
    t_eval = traj[:, 0]
    params = rs.scenario_params(SCENARIO)
    methods = ["RK45", "LSODA"] + ([] if quick else ["DOP853", "BDF"])
    scipy_res = {}
    agree = None
    for m in methods:
        t0 = time.perf_counter()
        r = rs.simulate(params, t_cmp, t_eval, m)
        wall = time.perf_counter() - t0
        scipy_res[m] = {"wall_s": wall, "nfev": r["nfev"], "segments": r["segments"], "impacts": r["impacts"],
                        "ratio": wall / cmp_["wall_s"], "ratio_vs_rust_1ms_output": wall / cmp_["wall_1ms_s"]}
        print(f"plant: SciPy {m} {wall:.3f} s ({r['nfev']} evaluations) vs Rust {cmp_['wall_s'] * 1e3:.2f} ms", flush=True)
        if m == "RK45":
            agree = agreement(t_eval, traj, r["y"], params["clearance"], traj[:, 7])
            # Same for LSODA below.
        else:
            scipy_res[m]["time_d_exceeds_1pct_s"] = agreement(
                t_eval, traj, r["y"], params["clearance"], traj[:, 7])["time_d_exceeds_1pct_s"]
    best = min(scipy_res, key=lambda k: scipy_res[k]["wall_s"])
    out = {"scenario": SCENARIO, "stop_time": t_cmp, "dt_out": DT_OUT, "rust": cmp_, "scipy": scipy_res,
           "scipy_best": best, "agreement": agree, "rtf": rust["rtf"], "stepping": rust["stepping"],
           "implicit_slip": rust.get("implicit_slip"),
           "outputs_cost": rust["outputs_cost"], "stiffness": rust["stiffness"],
           "sim_time": rust["sim_time"], "rtol": params["rel_tol"], "abs_tol": params["abs_tol"],
           "scipy_version": __import__("scipy").__version__}
    # SciPy against stiffness (the best method, a short span).
    if not quick:
        sweep = []
        for k in [2e9, 2e10, 2e11]:
            p = dict(params, contact_stiffness=k)
            te = np.round(np.arange(0, 0.2 + 1e-12, 1e-3), 10)
            t0 = time.perf_counter()
            r = rs.simulate(p, 0.2, te, best)
            sweep.append({"contact_stiffness": k, "stop_time": 0.2, "wall_s": time.perf_counter() - t0,
                          "nfev": r["nfev"]})
        out["scipy_stiffness"] = sweep
    # A second, harder scenario: backward dry whip (chaotic; the trajectories part early).
    second = "full_rub_seized_race"
    t2 = 0.05 if quick else 0.2
    with tempfile.TemporaryDirectory() as tmp:
        rj = Path(tmp) / "plant2.json"
        subprocess.run([rust_bin, str(rj), second, repr(t2), repr(DT_OUT), "", "", "3"], check=True)
        c2 = json.loads(rj.read_text())["compare"]
    tr2 = np.array(c2.pop("trajectory"))
    p2 = rs.scenario_params(second)
    res2 = {"scenario": second, "stop_time": t2, "rust": c2, "scipy": {}}
    for m in ["RK45", "LSODA"]:
        t0 = time.perf_counter()
        r = rs.simulate(p2, t2, tr2[:, 0], m)
        wall = time.perf_counter() - t0
        a = agreement(tr2[:, 0], tr2, r["y"], p2["clearance"], tr2[:, 7])
        res2["scipy"][m] = {"wall_s": wall, "nfev": r["nfev"], "ratio": wall / c2["wall_s"],
                            "time_d_exceeds_1pct_s": a["time_d_exceeds_1pct_s"],
                            "max_d_over_first_three_impacts": a["max_d_over_first_three_impacts"],
                            "first_three_impacts_end_s": a["first_three_impacts_end_s"]}
        if m == "RK45":
            res2["agreement"] = a
        print(f"plant: {second} SciPy {m} {wall:.3f} s vs Rust {c2['wall_s'] * 1e3:.2f} ms", flush=True)
    out["second"] = res2
    out_path.write_text(json.dumps(out, indent=1))
    return 0
