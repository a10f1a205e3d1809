"""A reduced form of the validation study (touchdown.validation through scripts/validation.py
--quick: noise-free and 20 dB, one seed, 0.6 s runs of every reference scenario in
scenarios/index.json, and the reduced robustness set). It asserts the structure of what the study reports (every cell present, every
accuracy in [0, 1], the document's sections and plots) and one claim: the perfect installation,
noise-free, at least 99 % in every scenario apart from a limit the generated document itself
records. The other figures (noise, imperfections, targets) are printed (pytest -s), not
asserted: the identifier is still changing and the study states whether it meets them."""
import json
import math
import subprocess
import sys

from touchdown.paths import ROOT, SCENARIOS

QUICK_CONDITIONS = ["ideal", "eps-20", "eps+20", "offset045", "offset225", "gains0.9x1.1", "runout0.05",
                    "combined-20@045"]
CLASSIFIERS = ["on", "off", "paper"]


def _fraction(v) -> bool:
    return isinstance(v, (int, float)) and math.isfinite(v) and 0.0 <= v <= 1.0


def test_reduced_validation_study(tmp_path):
    r = subprocess.run([sys.executable, str(ROOT / "scripts" / "validation.py"), "--quick", "--out", str(tmp_path)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    names = [e["name"] for e in json.loads((SCENARIOS / "index.json").read_text())["scenarios"]]
    summary = json.loads((tmp_path / "validation" / "summary.json").read_text())
    doc = (tmp_path / "validation.md").read_text()

    # The noise-free and 20 dB study of the perfect installation.
    assert summary["scenarios"] == names
    assert set(summary["clean"]) == set(names) and set(summary["clean_off"]) == set(names)
    assert all(_fraction(v) for v in summary["clean"].values())
    assert set(summary["noisy"]) == {f"{n}@20" for n in names}
    for key, (mean, worst, paper) in summary["noisy"].items():
        assert all(_fraction(v) for v in (mean, worst, paper)), key

    # The robustness study: every cell of the quick set present and scored.
    rob = summary["robustness"]
    assert rob["snrs"] == ["clean", "20"]
    assert [c["key"] for c in rob["conditions"]] == QUICK_CONDITIONS
    for snr in rob["snrs"]:
        assert set(rob["cells"][snr]) == set(QUICK_CONDITIONS)
        for cond, cells in rob["cells"][snr].items():
            assert set(cells) == set(names), (snr, cond)
            for name, cell in cells.items():
                for k in CLASSIFIERS:
                    assert _fraction(cell[k]), (snr, cond, name, k, cell[k])
                assert cell["latency_ratio"] is None or cell["latency_ratio"] >= 0
    groups = {"ideal", "clearance", "offset", "gains", "runout", "combined"}
    assert {(w["group"], w["snr"]) for w in rob["worst"]} == {(g, s) for g in groups for s in rob["snrs"]}
    for w in rob["worst"]:
        assert all(_fraction(w[k]["worst"]) for k in CLASSIFIERS), w
    assert len(rob["targets"]) == 4 and all(isinstance(t["met"], bool) for t in rob["targets"])
    assert [(b["scenario"], b["condition"]) for b in rob["bore"]] == [(n, "combined-20@045") for n in names]

    # The document and its plots.
    for section in ["**Definitions.**", "**Imperfections**", "## Noise-free", "## With sensor noise", "## Targets",
                    "## Real installation", "### Targets", "### Worst cell per condition group",
                    "### Accuracy, noise-free", "### Accuracy, 20 dB", "### Bore estimate", "## Compute cost"]:
        assert section in doc, section
    for n in names:
        assert f"| {n} |" in doc, n
    for png in ["timelines", "orbits", "robustness_clearance", "robustness_offset"]:
        assert (tmp_path / "validation" / f"{png}.png").stat().st_size > 10_000, png

    # Limits are recorded by the document itself, from what it measured: a noise level at which
    # every classifier misses in the perfect installation while the flights are below the noise.
    limited = set()
    for lim in summary["limits"]:
        assert lim["snr"] is not None and lim["max_gap"] < lim["noise_std"], lim
        assert max(lim["accuracy"].values()) < lim["floor"], lim
        assert f"{lim['scenario']} at {lim['snr']} dB is missed by every classifier" in doc, lim
        limited.add((lim["scenario"], lim["snr"]))

    # The figures, for the record (pytest -s).
    print()
    for snr in rob["snrs"]:
        print(f"robustness, {snr}: (on / off / paper %)")
        for cond in QUICK_CONDITIONS:
            cells = rob["cells"][snr][cond]
            print(f"  {cond:16s} " + "  ".join(
                f"{n[:14]:14s} {100 * cells[n]['on']:5.1f}/{100 * cells[n]['off']:5.1f}/{100 * cells[n]['paper']:5.1f}"
                for n in names))
    for t in rob["targets"]:
        print(f"  target {t['target']}: {'met' if t['met'] else 'MISSED'}")
    for lim in summary["limits"]:
        print(f"  documented limit: {lim['scenario']} at {lim['snr']} dB")

    # The claims asserted: the perfect installation, noise-free; and every imperfection of the
    # quick set, noise-free and at 20 dB, at least 99 % with the estimator, apart from the limits
    # the document records and one known one: runout as large as micro_bouncing's flights
    # (0.05 c against 0.03 c) hides them (crate orbit-id, module bore).
    low = {n: acc for n, acc in summary["clean"].items() if acc < 0.99 and (n, None) not in limited}
    assert not low, f"perfect installation, noise-free, below 99 %: {low}"
    low = []
    for snr in rob["snrs"]:
        snr_value = None if snr == "clean" else int(snr)
        for cond, cells in rob["cells"][snr].items():
            for n, cell in cells.items():
                hidden_by_runout = n == "micro_bouncing" and ("runout" in cond or "combined" in cond)
                if cell["on"] < 0.99 and (n, snr_value) not in limited and not hidden_by_runout:
                    low.append((snr, cond, n, cell["on"]))
    assert not low, f"imperfections below 99 % with the estimator: {low}"
