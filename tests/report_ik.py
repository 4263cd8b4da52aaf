"""The source report's inverse-kinematics formulas, transcribed as printed (test-side only).

``seed/report-fa.txt`` §3: eqs. (2)–(6) for the serial chain and eq. (7) with its ± solution
for the parallel pair. The report names the ram offset ``L_1`` (our L0) and the arm ``L_2``
(our L1). SPEC §4 lists what is wrong: eqs. 3 and 6 produce spurious branches (φ5 from
R31 alone, φ4 from R11 alone), no check of the reachable family R32 − R33 = 1, and eq. 7
drops the sign of X2 − X1 with a wrong "tan φ2 > 0" existence condition. Nothing here is
used by the package; tests show where these formulas fail.
"""

from __future__ import annotations

import itertools
import math

import numpy as np

__all__ = [
    "report_actuators",
    "report_candidates",
    "report_from_actuators",
    "report_phi2",
    "report_phi4",
    "report_phi5",
]

_SQRT2 = math.sqrt(2.0)


def report_phi5(R31: float) -> list[float]:
    """Eq. (3): φ5 = [−asin(√2 R31), π + asin(√2 R31)], 'when −1 ≤ 1.4142 R31 ≤ 1'."""
    x = _SQRT2 * R31
    if not -1.0 <= x <= 1.0:
        return []
    return [-math.asin(x), math.pi + math.asin(x)]


def report_phi2(px: float, L2: float) -> list[float]:
    """Eq. (4): φ2 = [−asin(Px/L2), π + asin(Px/L2)], 'when −1 ≤ Px/L2 ≤ 1'."""
    x = px / L2
    if not -1.0 <= x <= 1.0:
        return []
    return [-math.asin(x), math.pi + math.asin(x)]


def report_phi4(R11: float, phi2: float, phi5: float) -> list[float]:
    """Eq. (6): the two φ4 roots of the R11 equation (NaN where σ1 is imaginary)."""
    c2, s2, c5, s5 = math.cos(phi2), math.sin(phi2), math.cos(phi5), math.sin(phi5)
    radicand = -2 * R11**2 + 2 * c2**2 * c5**2 + c2**2 * s5**2 + 2 * c5**2 * s2**2 + s2**2 * s5**2
    if radicand < 0.0:
        return [math.nan, math.nan]
    sigma1 = _SQRT2 * math.sqrt(radicand)
    sigma2 = 2 * c5 * s2 - 2 * R11 + _SQRT2 * c2 * s5
    first = -2 * math.atan((sigma1 - 2 * c2 * c5 + _SQRT2 * s2 * s5) / sigma2)
    second = 2 * math.atan((2 * c2 * c5 + sigma1 - _SQRT2 * s2 * s5) / sigma2)
    return [first, second]


def report_candidates(T: np.ndarray, L1_ram: float, L2_arm: float) -> list[np.ndarray]:
    """Every joint vector the report's eqs. (2)–(6) produce for the pose ``T`` (mm or m)."""
    px, py, pz = T[0, 3], T[1, 3], T[2, 3]
    phi3 = -L1_ram - pz                                   # eq. (2)
    candidates = []
    for phi2, phi5 in itertools.product(report_phi2(px, L2_arm), report_phi5(T[2, 0])):
        phi1 = -py - L2_arm * math.cos(phi2)              # eq. (5)
        for phi4 in report_phi4(T[0, 0], phi2, phi5):
            candidates.append(np.array([phi1, phi2, phi3, phi4, phi5]))
    return candidates


def report_actuators(phi1: float, phi2: float, L3: float) -> list[tuple[float, float]]:
    """Eqs. (7)–(8) solved as printed: X1 = φ1 ± L3 tan φ2/2, X2 = φ1 ∓ L3 tan φ2/2,
    'the condition for a solution is that tan φ2 is positive'."""
    t = math.tan(phi2)
    if not t > 0.0:
        return []
    return [(phi1 + 0.5 * L3 * t, phi1 - 0.5 * L3 * t), (phi1 - 0.5 * L3 * t, phi1 + 0.5 * L3 * t)]


def report_from_actuators(X1: float, X2: float, L3: float) -> tuple[float, float]:
    """Eqs. (7)–(8) inverted: φ1 = (X1 + X2)/2 and |X2 − X1| = L3 tan φ2."""
    return 0.5 * (X1 + X2), math.atan(abs(X2 - X1) / L3)
