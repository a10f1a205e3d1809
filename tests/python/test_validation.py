"""A reduced form of the validation study (scripts/validation.py --quick: noise-free and
20 dB, one seed, 0.6 s runs of all six reference scenarios) with the accuracy floors of the
full study asserted per scenario."""
import json
import subprocess
import sys

from conftest import ROOT


def test_reduced_validation_study_meets_the_accuracy_floors(tmp_path):
    r = subprocess.run([sys.executable, str(ROOT / "scripts" / "validation.py"), "--quick", "--out", str(tmp_path)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    summary = json.loads((tmp_path / "validation" / "summary.json").read_text())
    assert len(summary["clean"]) == 6
    for name, acc in summary["clean"].items():
        assert acc >= 0.99, f"{name} noise-free: {acc:.3f}"
    for key, (mean, worst, paper) in summary["noisy"].items():
        assert worst >= 0.99, f"{key}: {worst:.3f}"
    doc = (tmp_path / "validation.md").read_text()
    assert "| pendulum_reference |" in doc and "## Targets" in doc
    assert (tmp_path / "validation" / "timelines.png").stat().st_size > 10_000
