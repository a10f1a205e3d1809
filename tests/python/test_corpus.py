"""The OrbitIdentifier FMU under fmpy on records of the orbit corpus (crates/orbit-corpus):
orbits that RotorTdb did not make, with the truth their own generators decide. `corpus-eval
--export` writes a fixed-seed sample as the sensors read them; the FMU, given the record's
clearance and sample rate, must identify them as the library does (docs/validation.md's
accuracy on the samples that count) and above a floor."""
from __future__ import annotations

import json
import subprocess

import numpy as np
import pytest
from fmpy import simulate_fmu

from touchdown.paths import FMU_DIR, ROOT

IDENT = FMU_DIR / "OrbitIdentifier.fmu"
SEED = 20261218


def export(tmp_path, family: str, records: int, snr: float | None = None) -> list[dict]:
    cmd = ["cargo", "run", "--release", "--quiet", "--locked", "-p", "corpus-eval", "--",
           "--family", family, "--records", str(records), "--seed", str(SEED), "--export", str(tmp_path)]
    if snr is not None:
        cmd += ["--snr", str(snr)]
    subprocess.run(cmd, cwd=ROOT, check=True)
    return json.loads((tmp_path / "index.json").read_text())


def fmu_accuracy(path, clearance: float, fs: float) -> float:
    data = np.genfromtxt(path, delimiter=",", names=True)
    signals = np.array(list(zip(data["time"], data["x"], data["y"])),
                       dtype=[("time", np.float64), ("x", np.float64), ("y", np.float64)])
    stop = float(data["time"][-1])
    r = simulate_fmu(str(IDENT), stop_time=stop, output_interval=1 / fs, input=signals,
                     start_values={"clearance": clearance, "sample_rate": fs}, output=["orbit_class"])
    # The output at communication point k holds the class after the samples up to k - 1
    # (fmpy applies the inputs at the start of each step); the record's sample k was taken at
    # time k/fs, so the class after it is the output at point k + 1.
    n = min(len(r) - 1, len(data))
    cls = r["orbit_class"][1:n + 1]
    truth = data["truth"][:n].astype(int)
    counted = data["counted"][:n] > 0
    return float(np.mean(cls[counted] == truth[counted]))


@pytest.mark.parametrize("family, snr, floor", [
    # Floors a few points under what the sample measured when they were set (100 % each).
    ("pendulum", None, 0.97),   # swings with and without a symmetric 1x ripple of the radius
    ("impact", None, 0.97),     # the independent rigid-impact model: chatter and bouncing
    ("pendulum", 20.0, 0.97),
])
def test_the_fmu_identifies_corpus_records_as_the_library_does(tmp_path, family, snr, floor):
    index = export(tmp_path, family, 3, snr)
    total_fmu, total_lib = 0.0, 0.0
    for rec in index:
        a = fmu_accuracy(tmp_path / rec["file"], rec["clearance"], rec["sample_rate"])
        print(f"{rec['file']} ({rec['kind']}): FMU {100 * a:.1f} %, library {100 * rec['accuracy']:.1f} %")
        # One sample of delay between the two readings of the same decisions.
        assert a == pytest.approx(rec["accuracy"], abs=0.01), rec
        total_fmu += a / len(index)
        total_lib += rec["accuracy"] / len(index)
    assert total_fmu >= floor, (total_fmu, total_lib)
