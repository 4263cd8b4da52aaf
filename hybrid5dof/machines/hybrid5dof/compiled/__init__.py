"""The hybrid machine's compiled simulation backend (numba) and its generated closed-form dynamics.

* :mod:`.layout`: the parameter vector the generated code reads (numpy only);
* :mod:`._generated`: M(q), h(q, q̇), RNEA, g and the closed loop's M, h (committed; regenerate
  with ``python -m hybrid5dof.machines.hybrid5dof.compiled.generate``, needs sympy);
* :mod:`.kernels`: the whole simulation loop in numba; :mod:`.backend`: what ``simulate`` calls;
* :mod:`.batch`: :func:`simulate_batch`; :mod:`.cache`: where the kernels are cached.

numba is imported only when a compiled run starts (:func:`.cache.load_kernels`).
"""

from __future__ import annotations

__all__: list[str] = []
