"""The reference scenarios of scenarios/index.json (RotorTdb start values, the clearance to
give the identifier, the stop time, the responses the plant shows) and the sensor noise of a
signal-to-noise ratio."""
from __future__ import annotations

import json
import math

from .paths import SCENARIOS


def index() -> list[dict]:
    """The entries of scenarios/index.json, in its order."""
    return json.loads((SCENARIOS / "index.json").read_text())["scenarios"]


def scenario_names() -> list[str]:
    return [e["name"] for e in index()]


def load_scenario(name: str) -> tuple[dict, dict]:
    """Start values and index entry of a named reference scenario."""
    entries = index()
    for entry in entries:
        if entry["name"] == name:
            return json.loads((SCENARIOS / entry["file"]).read_text()), entry
    names = ", ".join(e["name"] for e in entries)
    raise SystemExit(f"touchdown: unknown scenario {name!r}; the scenarios are: {names}")


def noise_std_for_snr(snr_db: float, clearance: float) -> float:
    """Noise standard deviation per axis for a signal-to-noise ratio in dB.

    The signal is the displacement of a rotor on its bearing, |x + i y| = c, whose power per
    axis is c^2 / 2: SNR = 10 log10((c^2 / 2) / sigma^2)."""
    return math.sqrt(clearance**2 / 2.0 / 10 ** (snr_db / 10.0))
