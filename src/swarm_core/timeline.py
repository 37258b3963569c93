"""The metrics of a run's time series: when it got viable, its CoM error at the paper's check time, when it got and
stayed within 1 cm. Pure; one implementation used by the bag summary (swarm_bags.bag), the pure closed loop's rows
(swarm_studies) and every table made from them.

Each run has two series, and every metric below exists for both:

* **the carriers'** (``com_error``, ``viable``: the robots touching the payload; this project's criterion), and
* **the paper's** (``live_com_error``, ``live_viable``: every live robot's position, touching or not). The paper's
  support polygon is "formed by the agents"; its robots do not grip and its curves have no drop-outs, so it counts
  every robot on the field. In its fault-free runs that is every robot; here a stopped, removed or malicious robot
  is not a live agent and is not counted (invariants.live_com_error).
"""
from __future__ import annotations

import math

import numpy as np

PAPER_CHECK_S = 30.0     # the paper's figures read the CoM error at 30 s from the experiment's start
SETTLED_M = 0.01         # "within 1 cm"


def first(t, mask):
    """The first time ``mask`` holds (None: never)."""
    idx = np.flatnonzero(mask)
    return float(t[idx[0]]) if len(idx) else None


def value_at(t, values, when):
    """The value at the last tick at or before ``when`` (None if the run is shorter or the value is undefined)."""
    if not len(t) or t[-1] < when - 1e-9:
        return None
    v = float(values[np.searchsorted(t, when + 1e-9) - 1])
    return v if math.isfinite(v) else None


def settled(t, mask):
    """First time after which ``mask`` holds until the end (None: it does not hold at the end)."""
    if not len(mask) or not mask[-1]:
        return None
    bad = np.flatnonzero(~mask)
    return float(t[bad[-1] + 1]) if len(bad) else float(t[0])


def metrics(t, error, viable, disperse_t: float = math.nan, prefix: str = "") -> dict:
    """The series' metrics, keys prefixed with ``prefix`` ("" for the carriers', "live_" for the paper's):
    time_to_viable_s, viable_after_dispersion_s (None for a run without dispersion), com_error_30s_m,
    time_to_1cm_s, settled_1cm_s, final_{prefix}com_error_m and final_{prefix}viable."""
    t = np.asarray(t, float)
    e = np.asarray(error, float)
    v = np.asarray(viable, bool)
    err = np.where(np.isfinite(e), e, np.inf)
    tv = first(t, v)
    last = float(e[-1]) if len(e) else math.nan
    return {
        f"{prefix}time_to_viable_s": tv,
        f"{prefix}viable_after_dispersion_s": None if tv is None or not math.isfinite(disperse_t)
        else max(0.0, tv - disperse_t),
        f"{prefix}com_error_30s_m": value_at(t, e, PAPER_CHECK_S),
        f"{prefix}time_to_1cm_s": first(t, err <= SETTLED_M),
        f"{prefix}settled_1cm_s": settled(t, err <= SETTLED_M),
        f"final_{prefix}com_error_m": last if math.isfinite(last) else None,
        f"final_{prefix}viable": bool(v[-1]) if len(v) else False,
    }


def both(t, com_error, viable, live_com_error, live_viable, disperse_t: float = math.nan) -> dict:
    """The carriers' metrics and the paper's (``live_``-prefixed) of one run."""
    return {**metrics(t, com_error, viable, disperse_t),
            **metrics(t, live_com_error, live_viable, disperse_t, "live_")}
