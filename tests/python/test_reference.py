"""The reference ports (touchdown.reference) against the FMUs they were written from: the
NumPy identifier makes the OrbitIdentifier FMU's decisions, analysis for analysis, on coupled
runs, and the SciPy plant follows the RotorTdb FMU's trajectory."""
from __future__ import annotations

import numpy as np
import pytest

from touchdown.cosim import System
from touchdown.fmu import parameters
from touchdown.paths import FMU_DIR, IDENTIFIER_FMU, PLANT_FMU
from touchdown.reference import orbit_id_numpy as oid
from touchdown.reference import rotor_scipy as rs
from touchdown.scenarios import load_scenario, noise_std_for_snr

STEP = 1e-4
ID_OUTPUTS = ["analyses", "orbit_class", "raw_class", "paper_class", "dominant_frequency", "whirl_frequency"]


@pytest.mark.parametrize("name, settings", [
    ("pendulum_reference", {}),
    ("full_rub_seized_race", {}),
    ("bouncing_unbalanced", {}),
    # Parameters that replace derived settings:
    ("pendulum_reference", {"pendulum_frequency": 25.0, "hysteresis": 3}),
    ("full_rub_seized_race", {"window_len": 1200, "hop": 150}),
], ids=["pendulum", "full_rub", "bouncing", "pendulum_set_frequency", "full_rub_set_window"])
def test_numpy_identifier_makes_the_fmu_decisions(name, settings):
    """0.6 s of a coupled run at 20 dB SNR: the port, with the settings the FMU derives from
    its parameters and fed the samples the FMU was fed, makes as many analyses, on the same
    grid (window and hop), with the same debounced, raw and paper-rule classes and the same
    frequencies. The port measures against the clearance and the sensor zero, so the FMU runs
    with bore_estimation = false. The mean radius ratio is not compared: the FMU's differs from
    the port's in permanent contact (by up to 2.5 % in these runs); the classes that depend on
    it are."""
    values, entry = load_scenario(name)
    c = entry["identifier_clearance"]
    values = dict(values, sensor_noise_std=noise_std_for_snr(20, c), noise_seed=3)
    ident_values = {"clearance": c, "sample_rate": 1 / STEP, "bore_estimation": False, **settings}
    with System(fmu_dir=FMU_DIR) as s:
        s.start(0.6, values, [ident_values])
        tr = s.run(0.6, STEP, record={s.plant: ["x", "y"], s.identifiers[0]: ID_OUTPUTS})
    plant, fmu = tr[s.plant], tr[s.identifiers[0]]
    settings = oid.Settings.from_parameters({**parameters(FMU_DIR / IDENTIFIER_FMU), **ident_values})
    # The identifier's sample k is the plant's output at communication point k (Jacobi).
    port = oid.run_vectorised(plant["x"][:-1], plant["y"][:-1], settings)
    # An analysis completes with the sample that fills its window and is decided on the next
    # push, whose outputs the communication point after it shows: two samples later (so an
    # analysis completed by the last sample is not seen by the end of the run).
    port = [d for d in port if d.analysis + 2 < len(tr.time)]

    points = np.flatnonzero(np.diff(fmu["analyses"]) > 0) + 1  # where an analysis appeared
    assert len(port) == fmu["analyses"][-1] == len(points) > 20
    np.testing.assert_array_equal(points, [d.analysis + 2 for d in port])
    for key, attr in [("orbit_class", "cls"), ("raw_class", "raw"), ("paper_class", "paper")]:
        np.testing.assert_array_equal(fmu[key][points], [getattr(d, attr) for d in port], err_msg=key)
    for key, attr in [("dominant_frequency", "fx"), ("whirl_frequency", "fz")]:
        np.testing.assert_allclose(fmu[key][points], [getattr(d, attr) for d in port], rtol=0, atol=1e-9,
                                   err_msg=key)
    assert port[-1].cls == entry["expected"][-1]["code"]  # the scenario's response, identified


@pytest.mark.parametrize("name, stop, tolerance, whole", [
    ("pendulum_reference", 0.1, 0.005, 6),
    ("bouncing_unbalanced", 0.05, 0.005, 0),  # chaotic: the two part after the third impact
    # Two impacts, then the backward dry whip in permanent contact from 9 ms on, which the two
    # follow together over the whole span.
    ("full_rub_seized_race", 0.05, 0.005, 2),
])
def test_scipy_plant_follows_the_fmu(name, stop, tolerance, whole):
    """The plant alone from the drop, on the FMU's communication grid (0.1 ms): the rotor
    centres differ by at most `tolerance` of the clearance and the spin speeds by 1e-5
    (relative), over the FMU's first three impacts, or (`whole` > 0) over the whole span with
    the same number of impacts, at least `whole`. The port has no housing stop, so the FMU's
    housing must stay inside its travel (model_validity bit 2 never set) for the comparison to
    hold."""
    values, _ = load_scenario(name)
    with System(identifiers=(), fmu_dir=FMU_DIR) as s:
        s.start(stop, values, [])
        tr = s.run(stop, STEP, record={s.plant: ["x_true", "y_true", "speed", "in_contact", "model_validity"]})
    fmu = tr[s.plant]
    assert not np.any(fmu["model_validity"] & 2), "the housing met its stop, which the port lacks"
    p = rs.scenario_params(name, FMU_DIR / PLANT_FMU)
    sim = rs.simulate(p, stop, tr.time, "RK45")
    np.testing.assert_array_equal(sim["t"], tr.time)
    y = sim["y"]

    contact = fmu["in_contact"]
    onsets = np.flatnonzero(~contact[:-1] & contact[1:]) + 1
    if whole:
        span = slice(None)
        assert sim["impacts"] == len(onsets) >= whole
    else:
        losses = np.flatnonzero(contact[:-1] & ~contact[1:]) + 1
        assert len(losses) >= 3 and sim["impacts"] >= 3
        span = slice(0, losses[2] + 1)
        assert sum(onsets < losses[2]) == 3, "the FMU's first three impacts"
    d = np.hypot(y[span, rs.IX] - fmu["x_true"][span], y[span, rs.IY] - fmu["y_true"][span]) / p["clearance"]
    assert d.max() <= tolerance, f"rotor centres {100 * d.max():.3f} % of c apart"
    np.testing.assert_allclose(y[span, rs.IW], fmu["speed"][span], rtol=1e-5)
