"""Test-side reference: the report's tool-frame Jacobian ``Jee`` exactly as printed.

Transcribed from seed/report-fa.txt ("ژاکوبین مجری نهایی"), including its σ1..σ11
abbreviations. Two known defects (SPEC §4) are kept on purpose:

* Jee(1,1) contains ``cos(φ3)`` (φ3 is the ram travel, a length!) where ``cos(φ5)`` belongs;
  ``fix_typo=True`` swaps it.
* The factors 9/20 and 9/40 are L1 = 0.45 and L1/2 with L1 in metres, while the report
  otherwise works in mm; ``l1`` replaces 0.45 to show what the mm version would need.
"""

from __future__ import annotations

import numpy as np

__all__ = ["report_jee"]


def report_jee(q: np.ndarray, *, fix_typo: bool = False, l1: float = 0.45) -> np.ndarray:
    """The report's Jee (6×5, rows [linear; angular]) at one configuration ``q`` (5,)."""
    _, p2, p3, p4, p5 = (float(x) for x in q)
    s, c, rt = np.sin, np.cos, np.sqrt(2.0)
    k20 = l1  # printed as 9/20
    k40 = l1 / 2.0  # printed as 9/40
    sg1 = c(p5) / 2 - 1 / 2
    sg2 = c(p5) / 2 + 1 / 2
    sg3 = rt * s(p5) / 2
    sg4 = k40 * rt * s(p4) * s(p5)
    sg5 = k40 * c(p4) * c(p5)
    sg6 = k40 * c(p4)
    sg7 = s(p2 + p4) / 2
    sg10 = s(p2 + p4 - p5)
    sg11 = s(p2 + p4 + p5)
    sg8 = rt * sg10 / 4
    sg9 = rt * sg11 / 4
    c_typo = c(p5) if fix_typo else c(p3)
    j11 = (
        c(p2) * c(p4) * c(p5) - c_typo * s(p2) * s(p4) - rt * c(p2) * s(p4) * s(p5) / 2 - rt * c(p4) * s(p2) * s(p5) / 2
    )
    j12 = k20 * c(p5) * s(p4) + k40 * rt * c(p4) * s(p5)
    return np.array(
        [
            [j11, j12, sg3, 0.0, 0.0],
            [sg8 - sg10 / 4 - sg7 - sg11 / 4 - sg9, sg6 + sg5 - sg4, sg1, 0.0, 0.0],
            [sg7 - sg10 / 4 - sg11 / 4 + sg8 - sg9, sg5 - sg6 - sg4, sg2, 0.0, 0.0],
            [0.0, sg3, 0.0, sg3, 0.0],
            [0.0, sg1, 0.0, sg1, -rt / 2],
            [0.0, sg2, 0.0, sg2, rt / 2],
        ]
    )
