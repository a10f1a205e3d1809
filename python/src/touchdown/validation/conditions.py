"""The conditions of the validation study: the noise levels and their accuracy targets, and
the installations of the robustness study (clearance parameter error, TDB wear, sensor zero
offset, sensor gains, runout, and their combinations), each in units of the scenario's true
clearance c."""
from __future__ import annotations

import math
from dataclasses import dataclass

SNRS = [40, 30, 20, 10, 5, 0]
STEP = 1e-4

# Robustness study.
ROBUST_SNRS = [None, 20, 10]
ROBUST_SEED = 1
OFFSET = 0.15  # sensor zero offset, in clearances
RUNOUT = 0.05  # sensor runout, in clearances
EPS = [-0.2, -0.1, 0.1, 0.2]
WEAR = [0.1, 0.2]
DIRECTIONS = [0, 45, 90, 135, 180, 225, 270, 315]
GAINS = [(0.9, 1.1), (1.1, 0.9), (0.9, 0.9), (1.1, 1.1)]
COMBINED = [(-0.2, 45), (0.2, 135), (-0.2, 225), (0.2, 315)]
COMBINED_GAINS = (0.9, 1.1)
CLASSIFIERS = [("on", "estimator on"), ("off", "estimator off"), ("paper", "paper rule")]
GROUPS = [
    ("ideal", "ideal"),
    ("clearance", "clearance parameter error"),
    ("wear", "TDB wear"),
    ("offset", "sensor zero offset"),
    ("gains", "sensor gains"),
    ("runout", "runout"),
    ("combined", "all combined"),
]


def floor_for(snr) -> float | None:
    """The accuracy target at a noise level (None: noise-free); None when there is none."""
    if snr is None or snr >= 20:
        return 0.99
    if snr >= 10:
        return 0.95
    return None


def snr_label(snr) -> str:
    return "noise-free" if snr is None else f"{snr} dB"


def snr_key(snr) -> str:
    return "clean" if snr is None else str(snr)


@dataclass(frozen=True)
class Condition:
    """An installation: imperfections of the plant's sensors and bore, and the clearance the
    identifier is given, all lengths in units of the scenario's true clearance c."""

    key: str
    group: str
    label: str
    eps: float = 0.0  # identifier clearance = (1 + eps) c
    wear: float = 0.0  # plant clearance_wear / c
    direction: float | None = None  # sensor zero offset direction [deg], magnitude OFFSET
    gains: tuple = (1.0, 1.0)
    runout: float = 0.0  # plant sensor_runout / c (phase 0)
    explicit: bool = False  # the plant with every integrator step explicit (implicit_slip false)

    def plant_values(self, c: float) -> dict:
        v = {"implicit_slip": False} if self.explicit else {}
        if self.wear:
            v["clearance_wear"] = self.wear * c
        if self.direction is not None:
            ox, oy = self.offset()
            v["sensor_offset_x"] = ox * c
            v["sensor_offset_y"] = oy * c
        if self.gains != (1.0, 1.0):
            v["sensor_gain_x"], v["sensor_gain_y"] = self.gains
        if self.runout:
            v["sensor_runout"] = self.runout * c
            v["sensor_runout_phase"] = 0.0
        return v

    def offset(self) -> tuple[float, float]:
        """The true bore centre in the sensors' frame, in clearances."""
        if self.direction is None:
            return 0.0, 0.0
        a = math.radians(self.direction)
        return OFFSET * math.cos(a), OFFSET * math.sin(a)

    def identifier_clearance(self, c: float) -> float:
        return (1.0 + self.eps) * c

    def equivalent_eps(self) -> float:
        """The clearance error the identifier makes against the bore the rotor meets."""
        return (1.0 + self.eps) / (1.0 + self.wear) - 1.0


def all_conditions() -> list[Condition]:
    out = [Condition("ideal", "ideal", "ideal")]
    out += [Condition(f"eps{100 * e:+.0f}", "clearance", f"clearance {100 * e:+.0f} %", eps=e) for e in EPS]
    out += [Condition(f"wear{w:g}", "wear", f"wear {w:g} c", wear=w) for w in WEAR]
    out += [Condition(f"offset{d:03d}", "offset", f"offset {d}°", direction=d) for d in DIRECTIONS]
    out += [Condition(f"gains{gx:g}x{gy:g}", "gains", f"gains {gx:g}/{gy:g}", gains=(gx, gy)) for gx, gy in GAINS]
    out += [Condition(f"runout{RUNOUT:g}", "runout", f"runout {RUNOUT:g} c", runout=RUNOUT)]
    out += [Condition(f"combined{100 * e:+.0f}@{d:03d}", "combined", f"{100 * e:+.0f} % @ {d}°",
                      eps=e, direction=d, gains=COMBINED_GAINS, runout=RUNOUT) for e, d in COMBINED]
    return out


# The ideal installation on a plant with every integrator step explicit: the identifier's
# classes on the two integrations of the same equations.
EXPLICIT = Condition("explicit", "integration", "ideal, every plant step explicit", explicit=True)
CONDITIONS = {c.key: c for c in all_conditions() + [EXPLICIT]}
QUICK_CONDITIONS = ["ideal", "eps-20", "eps+20", "offset045", "offset225", "gains0.9x1.1",
                    f"runout{RUNOUT:g}", "combined-20@045"]

