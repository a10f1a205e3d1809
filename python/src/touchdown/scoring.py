"""Scores of an identified class series against the plant's orbit_truth, per communication
point: the definitions of docs/validation.md, written once for the validation study, the
what-if studies and the demo.

- accuracy: the share of the counted communication points where the identified class equals
  the truth; `after(t, warmup)` counts every point after the warm-up (the demo, the studies),
  `scored_mask` also leaves out the points near a change of the truth (the validation study);
- truth stretches: the runs of constant truth; an established response is a stretch lasting
  two analysis windows or more;
- latency: for every established response, the time from its start (from the drop for the
  first one) to the instant after which the identified class equals it until the stretch
  ends; the studies' `first_time` is the simpler first instant a condition holds;
- held latency: for every stretch lasting two holds or more, the time from its start to the
  first instant after which the identified class equals it for `hold` seconds (the definition
  of `orbit_class::score::held_latencies`, used for the corpus too).
"""
from __future__ import annotations

import math

import numpy as np

CLASS_NAMES = {0: "none", 1: "bouncing", 2: "pendulum", 3: "full rub"}
CLASS_KEYS = ["none", "bouncing", "pendulum", "full_rub"]


def after(t: np.ndarray, warmup: float) -> np.ndarray:
    """The communication points after the warm-up."""
    return t >= warmup


def accuracy(ident: np.ndarray, truth: np.ndarray, mask: np.ndarray) -> float:
    """Share of the points in `mask` where the identified class equals the truth (NaN when
    no point counts)."""
    return float(np.mean(ident[mask] == truth[mask])) if mask.any() else math.nan


def stretches(truth: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Start and end (exclusive) indices of the runs of constant truth."""
    edges = np.flatnonzero(truth[1:] != truth[:-1]) + 1
    return np.r_[0, edges], np.r_[edges, len(truth)]


def scored_mask(t: np.ndarray, truth: np.ndarray, warmup: float, truth_window: float,
                window: float) -> np.ndarray:
    """Points that count: after the warm-up and away from changes of the truth, from one truth
    window before a change (the truth is a trailing-window estimate and changes late) to one
    analysis window after it (the identifier needs a window of the new response)."""
    mask = after(t, warmup)
    for tc in t[stretches(truth)[0][1:]]:
        mask &= ~((t >= tc - truth_window) & (t < tc + window))
    return mask


def latencies(t: np.ndarray, truth: np.ndarray, ident: np.ndarray, window: float) -> list:
    """Detection latency of every response, as (start, truth class, latency) per stretch.

    A stretch of constant truth lasting at least two analysis windows is an established
    response; its latency runs from its start (from the drop, t = 0, for the first one) to the
    instant after which the identified class equals it until the stretch ends (None: never).
    Shorter stretches are transients (the first impacts before a response settles); they are
    returned with latency "transient". Stretches of no touchdown are left out."""
    out = []
    first = True
    for s, e in zip(*stretches(truth)):
        if truth[s] == 0:
            continue
        if t[e - 1] - t[s] < 2 * window:
            out.append((float(t[s]), int(truth[s]), "transient"))
            continue
        origin = 0 if first else s
        first = False
        wrong = np.flatnonzero(ident[s:e] != truth[s])
        if len(wrong) == 0:
            settled = s
            # Already right at the start of the stretch: when did it become right?
            while settled > origin and ident[settled - 1] == truth[s]:
                settled -= 1
        elif wrong[-1] == e - s - 1:
            out.append((float(t[origin]), int(truth[s]), None))
            continue
        else:
            settled = s + wrong[-1] + 1
        out.append((float(t[origin]), int(truth[s]), float(t[settled] - t[origin])))
    return out


def established(lats: list) -> list:
    """The latencies of the established responses (None: never reported)."""
    return [l for (_, _, l) in lats if l != "transient"]


def latency_ratio(lats: list, window: float) -> float:
    """Slowest established response over its two-window target (inf: one never reported, 0: no
    established response)."""
    est = established(lats)
    if any(l is None for l in est):
        return math.inf
    return max((l / (2 * window) for l in est), default=0.0)


def shares(classes: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Share of the points in `mask` in each class 0..3."""
    return np.bincount(classes[mask], minlength=4)[:4] / mask.sum()


def first_time(t: np.ndarray, condition: np.ndarray) -> float:
    """The first communication point at which `condition` holds (NaN: never)."""
    hit = np.flatnonzero(condition)
    return float(t[hit[0]]) if hit.size else math.nan


HOLD = 0.05
"""How long the class must stay right for a response to count as found by the held latency [s]."""


def held_latencies(t: np.ndarray, truth: np.ndarray, ident: np.ndarray, hold: float = HOLD) -> list:
    """(start, truth class, latency or None) of every stretch of the truth other than no
    touchdown lasting at least two holds: from its start to the first point after which the
    identified class equals it for `hold` seconds within the stretch (None: never)."""
    out = []
    for s, e in zip(*stretches(truth)):
        k = int(truth[s])
        if k == 0 or t[e - 1] - t[s] < 2 * hold:
            continue
        found, since = None, None
        for i in range(s, e):
            if ident[i] != k:
                since = None
                continue
            if since is None:
                since = i
            if t[i] - t[since] >= hold:
                found = float(t[since] - t[s])
                break
        out.append((float(t[s]), k, found))
    return out


def first_delay(t: np.ndarray, cause: np.ndarray, effect: np.ndarray):
    """Time from the first point where `cause` holds to the first where `effect` does [s]; None
    when either never does."""
    a, b = np.flatnonzero(cause), np.flatnonzero(effect)
    return float(t[b[0]] - t[a[0]]) if len(a) and len(b) else None
