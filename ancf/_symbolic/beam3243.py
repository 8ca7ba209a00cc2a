"""Shape functions of the fully parameterised ANCF beam ``Beam3243``, derived with sympy.

Two nodes carry ``r``, ``r_x``, ``r_y``, ``r_z`` (Gerstmayr & Shabana, "Efficient integration
of the elastic forces and thin three-dimensional beam elements in the absolute nodal coordinate
formulation", ECCOMAS Multibody Dynamics 2005; the element of Chrono's
``ChElementBeamANCF_3243``). The position field is

.. math:: r(x, y, z) = \\sum_k a_k(\\xi) \\, m_k(y, z) \\, e_k , \\qquad \\xi = x / L ,

with the cubic Hermite functions of ``r``, ``r_x`` (derived here by solving the Hermite
conditions, :func:`ancf._symbolic.hermite.hermite_basis`), the linear Lagrange functions
``1 - xi``, ``xi`` for the cross-section gradients, and the section monomials ``m_k = 1`` for
``r``, ``r_x``, ``y`` for ``r_y`` and ``z`` for ``r_z``. The generated module holds the axial
factors ``a_k`` and their ``x`` derivatives, the centreline shape functions (``y = z = 0``:
zero for the section vectors), and the exact axial integrals ``L int a_k a_l dxi`` and
``L int a_k dxi`` (the mass and load factors; the section integrals ``int m_k m_l dA`` are
``A``, ``I_z = int y^2 dA`` and ``I_y = int z^2 dA``).

Regenerate with ``python -m ancf._symbolic.beam3243``.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import sympy as sp

from ancf._symbolic.hermite import L, derivation_hash, hermite_basis, xi

#: section monomial of each axial factor: 0 -> 1, 1 -> y, 2 -> z (node-major r, r_x, r_y, r_z)
MONOMIAL = (0, 0, 1, 2, 0, 0, 1, 2)
MAX_DER = 3


def axial_basis() -> list[sp.Expr]:
    """The 8 axial factors ``a_k(xi; L)`` in node-major order."""
    h = hermite_basis(2)
    return [h[0], h[1], 1 - xi, 1 - xi, h[2], h[3], xi, xi]


def _code(expr: sp.Expr) -> str:
    return sp.pycode(sp.horner(sp.expand(expr), wrt=xi))


def render() -> str:
    """Full text of ``ancf/_generated/beam3243.py``."""
    a = axial_basis()
    n = len(a)
    exprs = list(a)
    lines = [f"N_FUNCTIONS = {n}", f"MONOMIAL = {MONOMIAL}", "", ""]
    for fname, centre in (("beam3243_axial", False), ("beam3243_shape", True)):
        what = ("centreline shape functions (y = z = 0)" if centre else "axial factors a_k")
        lines.append(f"def {fname}(xi, L, der, out):")
        lines.append(f'    """Write the {n} {what} (der=0) or their der-th x-derivative at xi into out."""')
        for der in range(MAX_DER + 1):
            kw = "if" if der == 0 else "elif"
            lines.append(f"    {kw} der == {der}:")
            for i, b in enumerate(a):
                dexpr = sp.simplify(sp.diff(b, xi, der) / L**der)
                if centre and MONOMIAL[i] != 0:
                    dexpr = sp.Integer(0)
                exprs.append(dexpr)
                lines.append(f"        out[{i}] = {_code(dexpr)}")
        lines.append("    else:")
        lines.append(f"        for i in range({n}):")
        lines.append("            out[i] = 0.0")
        lines.append("")
        lines.append("")
    lines.append("def beam3243_axial_mass(L, out):")
    lines.append('    """Write L * int_0^1 a_k a_l dxi, shape (8, 8), into out."""')
    for i in range(n):
        for j in range(n):
            val = sp.factor(L * sp.integrate(a[i] * a[j], (xi, 0, 1)))
            exprs.append(val)
            lines.append(f"    out[{i}, {j}] = {sp.pycode(val)}")
    lines.append("")
    lines.append("")
    for fname, centre in (("beam3243_axial_load", False), ("beam3243_load", True)):
        lines.append(f"def {fname}(L, out):")
        lines.append('    """Write L * int_0^1 N_k dxi (%s)."""' % ("axial factors" if not centre else "centreline"))
        for i in range(n):
            val = sp.factor(L * sp.integrate(a[i], (xi, 0, 1)))
            if centre and MONOMIAL[i] != 0:
                val = sp.Integer(0)
            exprs.append(val)
            lines.append(f"    out[{i}] = {sp.pycode(val)}")
        lines.append("")
        lines.append("")
    lines.append("def beam3243_mass(L, out):")
    lines.append('    """Write the centreline mass factors L * int_0^1 N_k N_l dxi (zero rows for r_y, r_z)."""')
    for i in range(n):
        for j in range(n):
            val = sp.Integer(0)
            if MONOMIAL[i] == 0 and MONOMIAL[j] == 0:
                val = sp.factor(L * sp.integrate(a[i] * a[j], (xi, 0, 1)))
            lines.append(f"    out[{i}, {j}] = {sp.pycode(val)}")
    body = "\n".join(lines) + "\n"
    header = (
        '"""Generated shape functions of the ANCF element ``beam3243``. Do not edit.\n\n'
        "generator: ancf._symbolic.beam3243 (python -m ancf._symbolic.beam3243)\n"
        f"sympy: {sp.__version__}\n"
        f"derivation sha256: {derivation_hash(exprs)}\n"
        '"""\n\n'
    )
    return header + body


OUT = Path(__file__).resolve().parent.parent / "_generated" / "beam3243.py"


def main() -> None:
    text = render()
    fd, tmp = tempfile.mkstemp(dir=OUT.parent, suffix=".tmp")
    with os.fdopen(fd, "w") as f:
        f.write(text)
    os.replace(tmp, OUT)
    for stale in (OUT.parent.parent / "__pycache__").glob("_beam_kernels*.nb[ic]"):
        stale.unlink()
    print(f"wrote {OUT.name}")


if __name__ == "__main__":
    main()
