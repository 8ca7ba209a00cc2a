"""Hermite shape functions of the ANCF cable elements, derived with sympy.

The cubic cable (``Cable3``) interpolates ``r`` and ``r_x`` at two nodes, the quintic cable
(``Cable5``) ``r``, ``r_x`` and ``r_xx``. Shape functions are written in ``xi = x_local / L``
with the element length ``L``, so that ``r(x) = sum_i N_i(xi) e_i`` where ``e_i`` are the nodal
vectors in node-major order ``[r_0, r_x0, (r_xx0), r_1, r_x1, (r_xx1)]``. Derivatives with
respect to the reference coordinate ``x`` carry ``1/L**der``.

The derivation solves the Hermite interpolation conditions for a polynomial of degree
``2 m - 1`` (``m`` vectors per node) instead of copying textbook formulas, so the same code
derives both elements (Shabana, *Computational Continuum Mechanics*, ch. 6; Exudyn
ObjectANCFCable2D.rst for the cubic case).
"""

from __future__ import annotations

import hashlib

import sympy as sp

xi, L = sp.symbols("xi L", positive=True)


def hermite_basis(m: int) -> list[sp.Expr]:
    """Shape functions of the two-node Hermite element with ``m`` vectors per node.

    Returns the ``2 m`` functions of ``xi`` and ``L`` in node-major order.
    """
    deg = 2 * m - 1
    a = sp.symbols(f"a0:{deg + 1}")
    x = sp.Symbol("x")
    poly = sum(a[i] * x**i for i in range(deg + 1))
    basis = []
    for node_x in (0, 1):
        for d in range(m):
            conds = []
            for other_x in (0, 1):
                for e in range(m):
                    # derivative of order e with respect to the reference x = L xi
                    val = sp.diff(poly, x, e).subs(x, other_x) / L**e
                    target = 1 if (other_x == node_x and e == d) else 0
                    conds.append(sp.Eq(val, target))
            sol = sp.solve(conds, a, dict=True)[0]
            basis.append(sp.expand(poly.subs(sol).subs(x, xi)))
    return basis


def derivation_hash(exprs) -> str:
    """SHA-256 of the canonical form (``srepr``) of all derived expressions."""
    h = hashlib.sha256()
    for e in exprs:
        h.update(sp.srepr(e).encode())
    return h.hexdigest()


def _code(expr: sp.Expr) -> str:
    return sp.pycode(sp.horner(sp.expand(expr), wrt=xi))


def element_module(name: str, m: int) -> tuple[str, str]:
    """Source of the generated module for the element with ``m`` vectors per node.

    Returns ``(source_body, hash)``; the body contains the shape functions and their ``x``
    derivatives up to order 5, the exact consistent mass integrals and the load integrals.
    """
    basis = hermite_basis(m)
    n = len(basis)
    exprs = list(basis)
    lines = []
    lines.append(f"N_FUNCTIONS = {n}")
    lines.append("")
    # length orders and monomial tables: a short loop that numba compiles in a fraction of the
    # time of the expressions below (ancf._kernels uses them; the expressions serve Python)
    orders = []
    for i, b in enumerate(basis):
        k = i % m
        if sp.simplify(b / L**k).has(L):
            raise ValueError(f"shape function {i} is not L**{k} times a function of xi")
        orders.append(k)
    lines.append("#: length order k_i of function i: N_i(xi; L) = L**k_i N_i(xi; 1)")
    lines.append(f"LENGTH_ORDERS = {tuple(orders)}")
    lines.append("#: SHAPE_TABLE[der][i][j]: coefficient of xi**j of the der-th xi-derivative of N_i at")
    lines.append("#: L = 1; the der-th x-derivative is L**(k_i - der) sum_j SHAPE_TABLE[der][i][j] xi**j")
    lines.append("SHAPE_TABLE = (")
    for der in range(MAX_DER + 1):
        lines.append("    (")
        for i, b in enumerate(basis):
            unit = sp.expand(sp.diff(b, xi, der).subs(L, 1))
            coeffs = sp.Poly(unit, xi).all_coeffs()[::-1] if unit != 0 else []
            coeffs = [sp.Rational(c) for c in coeffs] + [sp.Integer(0)] * (n - len(coeffs))
            exprs.append(sp.Tuple(*coeffs))
            lines.append("        (" + ", ".join(repr(float(c)) for c in coeffs) + "),")
        lines.append("    ),")
    lines.append(")")
    lines.append("")
    lines.append("")
    lines.append(f"def {name}_shape(xi, L, der, out):")
    lines.append(
        f'    """Write the {n} shape functions (der=0) or their der-th x-derivative at xi into out."""'
    )
    for der in range(MAX_DER + 1):
        kw = "if" if der == 0 else "elif"
        lines.append(f"    {kw} der == {der}:")
        for i, b in enumerate(basis):
            dexpr = sp.simplify(sp.diff(b, xi, der) / L**der)
            exprs.append(dexpr)
            lines.append(f"        out[{i}] = {_code(dexpr)}")
    lines.append("    else:")
    lines.append("        for i in range(%d):" % n)
    lines.append("            out[i] = 0.0")
    lines.append("")
    lines.append("")
    # consistent mass: L * int_0^1 N_i N_j dxi (times rho A by the caller)
    lines.append(f"def {name}_mass(L, out):")
    lines.append(
        '    """Write L * int_0^1 N_i N_j dxi, shape (n, n), into out (multiply by rho*A)."""'
    )
    for i in range(n):
        for j in range(n):
            val = sp.factor(L * sp.integrate(basis[i] * basis[j], (xi, 0, 1)))
            exprs.append(val)
            lines.append(f"    out[{i}, {j}] = {sp.pycode(val)}")
    lines.append("")
    lines.append("")
    lines.append(f"def {name}_load(L, out):")
    lines.append('    """Write L * int_0^1 N_i dxi (consistent load of a unit uniform line load)."""')
    for i in range(n):
        val = sp.factor(L * sp.integrate(basis[i], (xi, 0, 1)))
        exprs.append(val)
        lines.append(f"    out[{i}] = {sp.pycode(val)}")
    return "\n".join(lines) + "\n", derivation_hash(exprs)


ELEMENTS = {"cable3": 2, "cable5": 3}

#: highest x-derivative of the generated shape functions (all nonzero ones of Cable5)
MAX_DER = 5


def render(name: str) -> str:
    """Full text of ``ancf/_generated/<name>.py``."""
    body, digest = element_module(name, ELEMENTS[name])
    header = (
        f'"""Generated shape functions of the ANCF element ``{name}``. Do not edit.\n\n'
        f"generator: ancf._symbolic.hermite (python -m ancf._symbolic)\n"
        f"sympy: {sp.__version__}\n"
        f"derivation sha256: {digest}\n"
        '"""\n\n'
    )
    return header + body
