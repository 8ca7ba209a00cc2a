"""Accuracy study of the ANCF cable mechanics against independent reference solutions.

Prints (1) the case-1 cantilever of Exudyn ANCFcantileverTest.py (FL^2/EI = 3, converged
ux = -0.508537304326, uy = -1.207239854550): tip error and free coordinates for Cable3,
C2-constrained Cable3 and Cable5 at 4, 16, 32 elements with the fitted order; (2) the
membrane-locking sweep (4 elements, PL^2/EI = 5, EA/EI = 1e2..1e10, against the extensible
elastica solved by shooting); (3) the pendulum of Berzeri & Shabana 2000 (largest stretch and
energy drift over 1 s). These are the figures quoted in the README.

    python benchmarks/accuracy_mechanics.py
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

import ancf

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from tests.ancf import test_dynamics as dyn  # noqa: E402
from tests.ancf import test_statics as sta  # noqa: E402

KINDS = {"Cable3": {}, "C2 Cable3": {"c2": True}, "Cable5": {"order": 5}}


def case1():
    ns = np.array([4, 16, 32])
    print("case-1 cantilever: tip error [m] / free coordinates")
    for name, kw in KINDS.items():
        errs, cells = [], []
        for n in ns:
            model = sta._case1(n, **kw)
            res = ancf.solve_static(model, steps=10, tol=1e-10)
            e, _ = sta._tip_error(res, sta.CASE1["ux"], sta.CASE1["uy"])
            errs.append(e)
            cells.append(f"{e:9.2e} / {model.reduction().n_free:4d}")
        order = sta._order(ns[:2], errs[:2])
        print(f"  {name:<10} " + "  ".join(cells) + f"   order (4 -> 16) {order:4.2f}")


def locking():
    ratios = [1e2, 1e4, 1e6, 1e8, 1e10]
    print("membrane locking, 4 elements, PL^2/EI = 5: tip error / L at EA/EI = "
          + ", ".join(f"{r:.0e}" for r in ratios))
    rows = {"default Cable3": {}, "C2 Cable3": {"c2": True}, "Cable5": {"order": 5},
            "5-point Gauss (Exudyn's rule)": {"axial_quadrature": ("gauss", 5), "axial_blend": None}}
    for name, kw in rows.items():
        e = sta._locking_errors(ratios, **kw)
        print(f"  {name:<30} " + " ".join(f"{v:9.2e}" for v in e))


def pendulum():
    print("flexible pendulum (8 elements, 1 s, dt 1e-3, rho_inf 1): max |r'| and energy drift")
    for name, kw in KINDS.items():
        st, drift = dyn._pendulum_stretch(**kw)
        print(f"  {name:<10} max |r'| {st.max():.4f}   drift {drift:.2e}")


if __name__ == "__main__":
    case1()
    locking()
    pendulum()
