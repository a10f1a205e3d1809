"""The three masters of the coupled system agree sample for sample: the fmpy FMU2Slave master
(touchdown.cosim), fmpy's SSP master on the SSP built by touchdown.ssp, and the Rust-native
master touchdown-cosim (through the fmi crate)."""
from __future__ import annotations

import csv
import subprocess

import numpy as np

from touchdown import cosim, ssp
from touchdown.paths import ROOT
from touchdown.scenarios import load_scenario

SCENARIO = "full_rub_seized_race"
STOP = 0.3
STEP = 1e-4


def reference():
    values, entry = load_scenario(SCENARIO)
    return cosim.run(values, entry["identifier_clearance"], STOP, STEP).columns


def test_ssp_master_matches_the_fmpy_master(tmp_path):
    ref = reference()
    archive = ssp.build(SCENARIO, tmp_path / "system.ssp", STEP)
    r = ssp.simulate(archive, STOP, STEP)
    # fmpy.ssp accumulates `time += step`, so round-off may give it one step more than n.
    n = len(ref["time"]) - 1
    assert len(r) in (n, n + 1)
    r = r[:n]
    # Row k of the SSP master holds the values at the end of step k.
    # fmpy.ssp's clock is a running sum, the other masters' is k * step: the communication
    # points differ in the last bits, so the Reals agree to round-off, the classes exactly.
    for name in ["orbit_class", "orbit_truth"]:
        prefix = "plant." if name == "orbit_truth" else "identifier."
        np.testing.assert_array_equal(r[prefix + name], ref[name][1:n + 1], err_msg=name)
    for ssp_name, ref_name in [("plant.x", "x"), ("plant.y", "y"), ("identifier.mean_radius_ratio", "mean_radius_ratio"),
                               ("identifier.whirl_frequency", "whirl_frequency")]:
        np.testing.assert_allclose(r[ssp_name], ref[ref_name][1:n + 1], rtol=1e-9, atol=1e-12, err_msg=ssp_name)


def test_rust_master_matches_the_fmpy_master(tmp_path):
    ref = reference()
    exe = ROOT / "target" / "release" / "touchdown-cosim"
    out = tmp_path / "native.csv"
    p = subprocess.run([str(exe), "--scenario", SCENARIO, "--stop-time", str(STOP), "--step", str(STEP),
                        "--csv", str(out)], capture_output=True, text=True, cwd=ROOT)
    assert p.returncode == 0, p.stderr
    with out.open() as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == len(ref["time"])
    for name in ["x", "y", "orbit_truth", "orbit_class", "mean_radius_ratio", "dominant_frequency", "whirl_frequency"]:
        native = np.array([float(r[name]) for r in rows])
        np.testing.assert_array_equal(native, ref[name], err_msg=name)
