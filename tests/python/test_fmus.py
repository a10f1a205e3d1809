"""The packaged FMUs under fmpy: validation, each unit alone, the coupled system, FMU-state
round trips and the Reset-based reuse that fmpy's parameter-variation example relies on."""
from __future__ import annotations

import json
import subprocess
import sys
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave

from touchdown import cosim, demo, scoring
from touchdown.paths import FMU_DIR, ROOT, SCENARIOS
from touchdown.scenarios import load_scenario

PLANT = FMU_DIR / "RotorTdb.fmu"
IDENT = FMU_DIR / "OrbitIdentifier.fmu"


@pytest.mark.parametrize("fmu", [PLANT, IDENT], ids=["RotorTdb", "OrbitIdentifier"])
def test_fmpy_validate_finds_no_problems(fmu):
    r = subprocess.run([sys.executable, "-m", "fmpy", "validate", str(fmu)], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "No problems found" in r.stdout


@pytest.mark.parametrize("fmu,ident", [(PLANT, "RotorTdb"), (IDENT, "OrbitIdentifier")])
def test_archive_layout(fmu, ident):
    with zipfile.ZipFile(fmu) as z:
        names = set(z.namelist())
        assert {"modelDescription.xml", f"binaries/linux64/{ident}.so", "documentation/index.html"} <= names
        assert all("\\" not in n and not n.startswith("./") for n in names)
        assert all(i.compress_type == zipfile.ZIP_DEFLATED for i in z.infolist())
        md = read_model_description(str(fmu))
        assert md.fmiVersion == "2.0" and md.coSimulation.modelIdentifier == ident
        version = next(line for line in (ROOT / "Cargo.toml").read_text().splitlines() if line.startswith("version ="))
        assert md.version == version.split('"')[1]
        html = z.read("documentation/index.html").decode()
        for v in md.modelVariables:
            if v.causality in ("input", "output", "parameter"):
                assert f"<code>{v.name}</code>" in html


def test_plant_alone_drops_onto_its_bearing():
    r = simulate_fmu(str(PLANT), stop_time=0.5, output_interval=1e-4,
                     output=["x", "y", "in_contact", "orbit_truth", "speed", "contact_force"])
    assert len(r) == 5001
    radius = np.hypot(r["x"], r["y"])
    # Free fall from the centre until the first contact (c = 0.25 mm). The AMB held the
    # geometric centre still, so the centre of mass (unbalance e = 1 um, at angle 0) leaves with
    # the whirl velocity e*Omega upwards: y = e*Omega*t - g t^2/2 - e sin(Omega t).
    t = r["time"]
    free = (t > 0) & (t < 0.007)
    e, omega = 1e-6, 2 * np.pi * 200
    expected = e * omega * t[free] - 9.81 * t[free] ** 2 / 2 - e * np.sin(omega * t[free])
    assert np.allclose(r["y"][free], expected, rtol=0, atol=1e-9)
    assert not r["in_contact"][free].any()
    assert radius[t > 0.2].mean() == pytest.approx(2.5e-4, rel=0.05)
    assert r["in_contact"][t > 0.2].all()
    assert set(np.unique(r["orbit_truth"][t > 0.2])) == {2}
    assert r["speed"][-1] < r["speed"][0]  # coast-down
    assert r["contact_force"].max() > 10 * 9.81 * 10  # impact forces well above the weight


def test_identifier_alone_on_a_backward_whirl():
    c, f_whirl, fs = 2.5e-4, -300.0, 10e3
    t = np.arange(0, 0.5, 1 / fs)
    x, y = c * np.cos(2 * np.pi * f_whirl * t), c * np.sin(2 * np.pi * f_whirl * t)
    signals = np.array(list(zip(t, x, y)), dtype=[("time", np.float64), ("x", np.float64), ("y", np.float64)])
    r = simulate_fmu(str(IDENT), stop_time=0.5, output_interval=1 / fs, input=signals,
                     start_values={"clearance": c, "sample_rate": fs},
                     output=["orbit_class", "whirl_frequency", "dominant_frequency", "ready", "mean_radius_ratio"])
    end = r[-1]
    assert end["ready"]
    assert end["orbit_class"] == 3
    assert end["whirl_frequency"] == pytest.approx(f_whirl, abs=10)
    assert end["dominant_frequency"] == pytest.approx(abs(f_whirl), abs=10)
    assert end["mean_radius_ratio"] == pytest.approx(1.0, abs=0.02)
    assert not r["ready"][0]


@pytest.mark.parametrize("name", ["pendulum_reference", "full_rub_seized_race"])
def test_coupled_run_identifies_the_response(name, tmp_path):
    values, entry = load_scenario(name)
    res = cosim.run(values, entry["identifier_clearance"], 0.6, 1e-4)
    c = res.columns
    acc = scoring.accuracy(c["orbit_class"], c["orbit_truth"], scoring.after(c["time"], 0.3))
    assert acc >= 0.95, f"{name}: agreement {acc:.3f}\n{demo.summarize(res, 0.3)}"
    demo.write_csv(res, tmp_path / "out.csv")
    header = (tmp_path / "out.csv").read_text().splitlines()[0].split(",")
    assert {"time", "orbit_class", "orbit_truth", "x", "y"} <= set(header)


@pytest.mark.parametrize("name", ["full_rub_seized_race", "pendulum_to_full_rub_seizure"])
def test_full_rub_stays_at_the_wall_inside_the_mechanics_ranges(name):
    """The dry-whip scenarios coupled over their whole run: the identifier's mean radius ratio
    stays below 1.5 (the whip is held by the housing's travel and the Hertz range, so the
    rotor never runs far past the bore), the identifier reports full rub throughout the
    scenario's full-rub span, and the plant never leaves the Hertz range or meets its stop
    (model_validity bits 1 and 2; bit 4, the seized race's temperature, is documented in
    docs/scenarios.md)."""
    values, entry = load_scenario(name)
    c = cosim.run(values, entry["identifier_clearance"], entry["stop_time"], 1e-4).columns
    assert c["mean_radius_ratio"].max() < 1.5
    span = entry["expected"][-1]
    assert span["code"] == 3
    sel = (c["time"] >= span["from"]) & (c["time"] <= span["to"])
    assert np.mean(c["orbit_class"][sel] == 3) >= 0.95
    assert not np.any(c["model_validity"] & 3), np.bitwise_or.reduce(c["model_validity"])


def test_main_job_script_writes_csv_and_plots(tmp_path):
    r = subprocess.run([sys.executable, str(ROOT / "scripts" / "cosim.py"), "--scenario", "pendulum_reference",
                        "--stop-time", "0.4", "--out", str(tmp_path)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "agreement with orbit_truth" in r.stdout
    for f in ["cosim.csv", "orbit.png", "x_t.png", "spectrum.png", "classes.png"]:
        assert (tmp_path / f).stat().st_size > 1000, f


def _slave(fmu, name):
    from fmpy import extract

    md = read_model_description(str(fmu))
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(fmu)),
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    s.instantiate()
    return md, s


def _vr(md, name):
    return next(v.valueReference for v in md.modelVariables if v.name == name)


def test_fmu_state_round_trip_is_bit_identical_under_fmpy():
    md, s = _slave(PLANT, "p")
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    vx = [_vr(md, "x"), _vr(md, "y"), _vr(md, "inner_race_speed")]
    h = 1e-4
    for k in range(300):
        s.doStep(k * h, h)
    state = s.getFMUstate()
    blob = s.serializeFMUstate(state)
    first = []
    for k in range(300, 600):
        s.doStep(k * h, h)
        first.append(s.getReal(vx))
    s.setFMUstate(state)
    again = []
    for k in range(300, 600):
        s.doStep(k * h, h)
        again.append(s.getReal(vx))
    assert again == first
    s.setFMUstate(s.deSerializeFMUstate(blob))
    third = []
    for k in range(300, 600):
        s.doStep(k * h, h)
        third.append(s.getReal(vx))
    assert third == first
    s.freeFMUstate(state)
    s.terminate()
    s.freeInstance()


def test_reset_reuses_one_instance_like_parameter_variation():
    """fmpy's parameter_variation example: one FMU2Slave per worker, reset() between points."""
    md, s = _slave(PLANT, "worker")
    mu = _vr(md, "friction_coefficient")
    out = [_vr(md, "x"), _vr(md, "y")]

    def point(value):
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.setReal([mu], [value])
        s.exitInitializationMode()
        for k in range(500):
            s.doStep(k * 1e-4, 1e-4)
        r = s.getReal(out)
        s.terminate()
        s.reset()
        return r

    a = point(0.1)
    b = point(0.3)
    a2 = point(0.1)
    assert a == a2, "Reset must return to the start values"
    assert a != b
    s.freeInstance()


def test_scenario_files_are_start_values():
    index = json.loads((SCENARIOS / "index.json").read_text())
    md = read_model_description(str(PLANT))
    params = {v.name for v in md.modelVariables if v.causality == "parameter"}
    assert len(index["scenarios"]) == 7
    for e in index["scenarios"]:
        values = json.loads((SCENARIOS / e["file"]).read_text())
        assert set(values) <= params, f"{e['name']}: unknown {set(values) - params}"


def test_readme_variable_tables_are_current():
    r = subprocess.run([sys.executable, str(ROOT / "scripts" / "variable_tables.py"), "--check"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr


def _scenario_entries():
    return json.loads((SCENARIOS / "index.json").read_text())["scenarios"]


@pytest.mark.parametrize("entry", _scenario_entries(), ids=lambda e: e["name"])
def test_each_scenario_shows_its_documented_response_under_fmpy(entry):
    start = json.loads((SCENARIOS / entry["file"]).read_text())
    r = simulate_fmu(str(PLANT), stop_time=entry["stop_time"], output_interval=1e-4,
                     start_values=start, output=["orbit_truth"])
    for span in entry["expected"]:
        sel = (r["time"] >= span["from"]) & (r["time"] <= span["to"])
        share = np.mean(r["orbit_truth"][sel] == span["code"])
        assert share >= 0.99, f"{entry['name']} {span}: {share:.3f}"
