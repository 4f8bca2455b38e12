"""The paper's fitted curves (Zhao et al. 2020; SPEC section 4), shared by the plot scripts.

Fn0(h) = a (exp(b h) - 1) [N] and SC(h) = a (exp(b h) - 1) [kPa], h in mm, fitted at
v = 0.6, 1.0 and 1.4 m/s. Between and beyond those speeds the curve values are interpolated
(extrapolated) linearly in v, as ResponseSurface::Paper() does in calibration/fit.
"""
import math

PAPER_SPEEDS = (0.6, 1.0, 1.4)
FN0 = {0.6: (4000.0, 0.009026), 1.0: (6025.0, 0.007269), 1.4: (8260.0, 0.006015)}
SC = {0.6: (-550.3, -0.03747), 1.0: (-517.8, -0.03762), 1.4: (-497.5, -0.03783)}


def _curve(table, depth_mm, speed_mps):
    if depth_mm <= 0:
        return 0.0
    values = [a * (math.exp(b * depth_mm) - 1.0) for a, b in (table[v] for v in PAPER_SPEEDS)]
    hi = 1
    while hi + 1 < len(PAPER_SPEEDS) and PAPER_SPEEDS[hi] < speed_mps:
        hi += 1
    v0, v1 = PAPER_SPEEDS[hi - 1], PAPER_SPEEDS[hi]
    t = (speed_mps - v0) / (v1 - v0)
    return (1 - t) * values[hi - 1] + t * values[hi]


def fn0_N(depth_mm, speed_mps):
    """The paper's Fn0 [N] for the 1100 mm roller at depth h [mm] and speed v [m/s]."""
    return _curve(FN0, depth_mm, speed_mps)


def sc_kPa(depth_mm, speed_mps):
    """The paper's compactness SC [kPa] at depth h [mm] and speed v [m/s]."""
    return _curve(SC, depth_mm, speed_mps)


def label(speed_mps):
    """How the paper's curve at this speed was obtained."""
    if any(abs(speed_mps - v) < 1e-9 for v in PAPER_SPEEDS):
        return "paper"
    if PAPER_SPEEDS[0] < speed_mps < PAPER_SPEEDS[-1]:
        return "paper (interpolated in v)"
    return "paper (extrapolated in v)"
