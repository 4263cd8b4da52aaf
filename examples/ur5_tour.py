"""The toolkit on example-robot-data's ur5: dynamics identities, numerical IK, computed torque, plots, HTML.

A thin entry point to ``generic_arm.run``, which works unchanged on any arm it knows.
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from generic_arm import run

if __name__ == "__main__":
    run("ur5", Path("out/examples/ur5"))
