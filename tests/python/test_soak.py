"""The random-parameter soak of RotorTdb (touchdown.soak) in its quick form: a fixed-seed sample
of parameter points from the ranges of the packaged FMU's modelDescription.xml, each run under
fmpy. Every point completes, is refused at initialisation, or stops at the work bound, each
with its message; no communication step takes more integrator steps than the bound. The work
is counted in integrator steps (the output steps_in_communication_step), not in time. The long
soak is scripts/soak.py; its figures are in docs/hardening.md."""
from __future__ import annotations

import re

import pytest

from touchdown import soak
from touchdown.fmu import parameters
from touchdown.paths import FMU_DIR, PLANT_FMU

FMU = FMU_DIR / PLANT_FMU
# A few dozen points of 20 ms at a 1 ms communication step: long enough for the rotor to
# reach the bearing at most points, short enough for seconds in all.
POINTS, SEED, STOP, STEP = 30, 2026, 0.02, 1e-3


@pytest.fixture(scope="module")
def outcomes():
    runner = soak.Soak(FMU)
    try:
        return [runner.run_point(v, STOP, STEP) for v in soak.sample(FMU, SEED, POINTS)]
    finally:
        runner.close()


def test_the_sample_is_drawn_from_the_ranges_as_documented():
    points = soak.sample(FMU, SEED, POINTS)
    assert points == soak.sample(FMU, SEED, POINTS), "a fixed seed gives the same points"
    variables = soak.variables(FMU)
    candidates = soak._candidates(FMU)
    drawn = [len(p) / len(candidates) for p in points]
    assert 0.3 < sum(drawn) / len(drawn) < 0.7, "about half the parameters drawn"
    for p in points:
        for name, value in p.items():
            v = variables[name]
            assert name not in soak.HELD and v.causality == "parameter"
            if v.type == "Real":
                assert float(v.min) <= value <= float(v.max), (name, value)
    # Spans over 100x are drawn log-uniform: the mass's median is near the geometric mean.
    masses = sorted(p["rotor_mass"] for p in soak.sample(FMU, SEED, 400) if "rotor_mass" in p)
    v = variables["rotor_mass"]
    geometric = (float(v.min) * float(v.max)) ** 0.5
    assert geometric / 10 < masses[len(masses) // 2] < geometric * 10


def test_every_point_ends_in_one_of_the_three_ways_with_its_message(outcomes):
    kinds = {o.kind for o in outcomes}
    # A step-size underflow (fmi2Discard, "discarded") is the integrator's other documented
    # limit; this sample has none, and anything else is a failure.
    assert kinds <= {"completed", "refused", "stopped"}, [
        (o.kind, o.message, o.values) for o in outcomes if o.kind == "other"]
    assert {"completed", "refused"} <= kinds, kinds
    for o in outcomes:
        if o.kind == "refused":
            # The plant's ParamError: the parameter, the value and what was expected.
            assert re.search(r"parameter `\w+` = .* is invalid: expected", o.message), o.message
            assert o.steps == 0
        elif o.kind == "stopped":
            assert f"max_steps_per_communication_step = {o.bound}" in o.message
            assert "limits it" in o.message and "look at" in o.message, o.message
        else:
            assert o.simulated == pytest.approx(STOP)


def test_no_communication_step_takes_more_steps_than_the_bound(outcomes):
    bound = parameters(FMU)[soak.BOUND]
    ran = [o for o in outcomes if o.kind != "refused"]
    assert ran and all(o.bound == bound for o in ran)
    for o in ran:
        assert 0 < o.most_in_one_step <= bound, (o.most_in_one_step, o.values)
        assert o.steps >= o.most_in_one_step
    # The work is counted: a completed point takes at least one step per communication step.
    for o in ran:
        if o.kind == "completed":
            assert o.steps >= round(STOP / STEP)
