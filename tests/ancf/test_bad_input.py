"""Bad input to the public functions of :mod:`ancf`, organised by rule, not by function.

1. Sizes are checked before allocation (:class:`ancf.LimitError` naming value and limit).
2. Types are checked at the public boundary: bools, ``None``, strings (numeric ones too),
   complex numbers, ragged lists, wrong objects and unknown option values raise the package's
   own error naming the value.
3. No non-finite numbers come out of accepted input.
4. Messages name the actual value.

A new public function joins by being listed once in the tables below (a callable taking the
bad value, the error class, and a regex of what the message must name).
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.interpolate import BSpline

import ancf
from ancf import (AncfError, BSplineError, BSplineSurface, CableMesh, LimitError, MeshError,
                  Model, ParameterError, Section)

MESH = CableMesh.straight(2.0, 4)
QUINTIC = CableMesh.straight(2.0, 4, order=5)
SEC = Section.rectangle(0.01, 0.01, 2e11, 0.3, 7800.0)
SPLINE = ancf.to_bspline(ancf.fit(
    lambda x, nu: np.stack([np.cos(x + nu * np.pi / 2), np.sin(x + nu * np.pi / 2), 0 * x], -1),
    np.linspace(0.0, 1.0, 5)))
T01 = np.r_[0.0, 0.0, 1.0, 1.0]
SURF = BSplineSurface(T01, T01, 1, 1, np.arange(12.0).reshape(2, 2, 3))
LINE = lambda x, nu: np.stack([x if nu == 0 else np.full_like(x, 1.0 * (nu == 1)),  # noqa: E731
                               0 * x, 0 * x], -1)


def model():
    return Model(MESH, SEC).clamp(0)


def mesh_x(x):
    x = np.asarray(x, dtype=float)
    return CableMesh(x, np.c_[x, 0 * x, 0 * x], np.tile([1.0, 0, 0], (x.size, 1)))


def assert_raises(fn, error, match):
    with pytest.raises(error) as info:
        fn()
    msg = str(info.value)
    assert re.search(match, msg), f"message {msg!r} does not name {match!r}"
    assert "np.float64" not in msg and "np.int64" not in msg, msg
    return msg


# ================================================================ rule 1: sizes before allocation
SIZES = [
    ("straight 10**10", lambda: CableMesh.straight(2.0, 10**10), r"10000000000.*max_nodes = 1000000"),
    ("straight 1e300 elements", lambda: CableMesh.straight(2.0, 1e300), r"max_nodes"),
    ("evaluate 10**7+1", lambda: MESH.evaluate(np.zeros(10**7 + 1)), r"10000001.*max_points"),
    ("evaluate_element broadcast", lambda: MESH.evaluate_element(np.zeros((4000, 1), int),
                                                               np.zeros(4000)), r"\(4000, 4000\).*max_points"),
    ("closest_point samples", lambda: ancf.closest_point(MESH, [0, 0, 0], samples_per_element=10**9),
     r"1000000000.*max_points"),
    ("closest_point candidates", lambda: ancf.closest_point(MESH, [0, 0, 0], candidates=10**8),
     r"100000000.*max_points"),
    ("fit 2e6 nodes", lambda: ancf.fit(LINE, np.linspace(0, 1, 2 * 10**6)), r"2000000 nodes.*max_nodes"),
    ("interpolate 2e6 nodes", lambda: ancf.interpolate(np.linspace(0, 1, 2 * 10**6), np.zeros((2, 3)),
                                                       np.zeros((2, 3))), r"max_nodes"),
    ("from_bspline 2e6 knots", lambda: ancf.from_bspline(BSpline(np.r_[[0.0] * 4, np.linspace(0, 1, 2 * 10**6)[1:-1], [1.0] * 4], np.zeros((2 * 10**6 + 2, 3)), 3)),
     r"2000006 knots.*max_nodes"),
    ("surface grid 10**4 x 10**4", lambda: SURF.grid(np.zeros(10**4), np.zeros(10**4)),
     r"\(10000, 10000\).*max_points"),
    ("surface call broadcast", lambda: SURF(np.zeros((5000, 1)), np.zeros(5000)), r"max_points"),
    ("shape_functions 10**7+1", lambda: ancf.Cable3.shape_functions(np.zeros(10**7 + 1), 1.0), r"max_points"),
]


@pytest.mark.parametrize("fn, match", [c[1:] for c in SIZES], ids=[c[0] for c in SIZES])
def test_sizes_are_checked_before_allocation(fn, match):
    assert_raises(fn, LimitError, match)


def test_limits_are_adjustable_and_restored():
    old = ancf.set_limits(max_nodes=8)
    try:
        assert_raises(lambda: CableMesh.straight(1.0, 8), LimitError, r"9 nodes.*max_nodes = 8")
        assert CableMesh.straight(1.0, 7).n_nodes == 8  # at the limit: accepted
    finally:
        ancf.set_limits(**old)
    assert CableMesh.straight(1.0, 8).n_nodes == 9


@pytest.mark.parametrize("kw, match", [({"max_nodes": 0}, r"max_nodes.*got 0"),
                                       ({"max_points": True}, r"bool True"),
                                       ({"max_steps": "10"}, r"str '10'"),
                                       ({"max_stuff": 10}, r"max_stuff")])
def test_set_limits_refuses_bad_values(kw, match):
    before = dict(vars(ancf._validate.LIMITS))
    assert_raises(lambda: ancf.set_limits(**kw), ParameterError, match)
    assert dict(vars(ancf._validate.LIMITS)) == before


# ================================================================ rule 2: types at the boundary
#: values that are not real numbers, with the text the message must show for each
NOT_REAL = [(True, r"bool True"), (None, r"None"), ("5", r"'5'"), ("abc", r"'abc'"),
            (1 + 2j, r"1\+2j|complex"), (b"1", r"b'1'|bytes"), ([1.0, [2.0, 3.0]], r"ragged|list"),
            (object(), r"object")]

#: public callables of one numeric argument (scalar or array); each must refuse NOT_REAL
SCALAR_TAKERS = {
    "CableMesh.straight length": (lambda v: CableMesh.straight(v, 4), MeshError),
    "CableMesh.straight n_elements": (lambda v: CableMesh.straight(2.0, v), MeshError),
    "CableMesh x": (lambda v: CableMesh([0.0, v], np.zeros((2, 3)), np.ones((2, 3))), MeshError),
    "CableMesh r": (lambda v: CableMesh([0.0, 1.0], [[0, 0, 0], [v, 0, 0]], np.ones((2, 3))), MeshError),
    "evaluate x": (lambda v: MESH.evaluate(v), MeshError),
    "evaluate der": (lambda v: MESH.evaluate(1.0, der=v), MeshError),
    "evaluate_element xi": (lambda v: MESH.evaluate_element(0, v), MeshError),
    "curvature": (lambda v: ancf.curvature(MESH, v), MeshError),
    "torsion": (lambda v: ancf.torsion(QUINTIC, v), MeshError),
    "arc_length": (lambda v: ancf.arc_length(MESH, v), MeshError),
    "closest_point": (lambda v: ancf.closest_point(MESH, [0.0, v, 0.0]), AncfError),
    "closest_point samples": (lambda v: ancf.closest_point(MESH, [0, 0, 0], samples_per_element=v), ParameterError),
    "interpolate x": (lambda v: ancf.interpolate([0.0, v], np.zeros((2, 3)), np.ones((2, 3))), MeshError),
    "fit x_nodes": (lambda v: ancf.fit(LINE, [0.0, v]), MeshError),
    "fit c1_at": (lambda v: ancf.fit(LINE, [0.0, 0.5, 1.0], c1_at=v) if v is not None else _refuse(v, MeshError),
                  MeshError),
    "to_bspline rel": (lambda v: ancf.to_bspline(MESH, rel=v) if v is not None else _refuse(v, BSplineError), BSplineError),
    "knot_multiplicities rel": (lambda v: ancf.knot_multiplicities(MESH, rel=v) if v is not None else _refuse(v, BSplineError), BSplineError),
    "from_bspline tol": (lambda v: ancf.from_bspline(SPLINE, tol=v), BSplineError),
    "RationalBSpline weights": (lambda v: ancf.RationalBSpline(SPLINE, [1.0, v] + [1.0] * (SPLINE.c.shape[0] - 2)), BSplineError),
    "BSplineSurface u": (lambda v: SURF(v, 0.5), BSplineError),
    "BSplineSurface grid v": (lambda v: SURF.grid([0.5], v), BSplineError),
    "BSplineSurface control": (lambda v: BSplineSurface(T01, T01, 1, 1, [[[0, 0, 0], [0, 1, 0]], [[1, 0, 0], [1, 1, v]]]), BSplineError),
    "Section E": (lambda v: Section(E=v, A=1e-4, I=1e-8, rho=7800.0), ParameterError),
    "Section nu": (lambda v: Section(E=2e11, A=1e-4, I=1e-8, rho=7800.0, nu=v) if v is not None else _refuse(v),
                   ParameterError),
    "Section.rectangle width": (lambda v: Section.rectangle(v, 0.01, 2e11, 0.3, 7800.0), ParameterError),
    "Model axial_blend": (lambda v: Model(MESH, SEC, axial_blend=v) if v is not None else _refuse(v), ParameterError),
    "Model.point_force F": (lambda v: model().point_force(1, [0.0, 0.0, v]), ParameterError),
    "Model.point_force node": (lambda v: model().point_force(v, [0.0, 0.0, 1.0]), ParameterError),
    "Model.gravity": (lambda v: model().gravity(v), ParameterError),
    "Model.fix values": (lambda v: model().fix([7], [v]), ParameterError),
    "Model.constrain value": (lambda v: model().constrain([7], [1.0], v), ParameterError),
    "Cable3.shape_functions length": (lambda v: ancf.Cable3.shape_functions([0.5], v), ParameterError),
    "Cable3.mass_integrals length": (lambda v: ancf.Cable3.mass_integrals(v), ParameterError),
}


def _refuse(v, error=ParameterError):  # None is a documented value there (the default)
    raise error(f"value {v!r} (None is allowed here)")


@pytest.mark.parametrize("name", sorted(SCALAR_TAKERS))
@pytest.mark.parametrize("value, shown", NOT_REAL, ids=[repr(v[0])[:12] for v in NOT_REAL])
def test_non_real_values_are_refused_naming_them(name, value, shown):
    fn, error = SCALAR_TAKERS[name]
    with pytest.raises(error) as info:
        fn(value)
    msg = str(info.value)
    assert re.search(shown, msg) or "None is allowed" in msg, f"{name}: {msg!r} does not show {shown}"


WRONG_OBJECTS = [
    ("curvature('mesh')", lambda: ancf.curvature("mesh", 1.0), ParameterError, r"str 'mesh'"),
    ("arc_length(None)", lambda: ancf.arc_length(None, 1.0), ParameterError, r"NoneType"),
    ("closest_point(1)", lambda: ancf.closest_point(1, [0, 0, 0]), ParameterError, r"int 1"),
    ("to_bspline('m')", lambda: ancf.to_bspline("m"), BSplineError, r"str"),
    ("knot_multiplicities(None)", lambda: ancf.knot_multiplicities(None), ParameterError, r"NoneType"),
    ("c2_basis('m')", lambda: ancf.c2_basis("m"), ParameterError, r"str 'm'"),
    ("c2_constraints(3)", lambda: ancf.c2_constraints(3), ParameterError, r"int 3"),
    ("from_bspline(None)", lambda: ancf.from_bspline(None), BSplineError, r"NoneType"),
    ("from_bspline(mesh)", lambda: ancf.from_bspline(MESH), BSplineError, r"CableMesh"),
    ("RationalBSpline('s')", lambda: ancf.RationalBSpline("s", [1.0]), BSplineError, r"str"),
    ("fit(curve=3)", lambda: ancf.fit(3, [0.0, 1.0]), ParameterError, r"int"),
    ("Model('mesh')", lambda: Model("mesh", SEC), ParameterError, r"str"),
    ("Model(section=1)", lambda: Model(MESH, 1), ParameterError, r"int"),
    ("fit(curve returns text)", lambda: ancf.fit(lambda x, nu: "abc", [0.0, 1.0]), ParameterError, r"'abc'"),
    ("fit(curve returns None)", lambda: ancf.fit(lambda x, nu: None, [0.0, 1.0]), ParameterError, r"None"),
]


@pytest.mark.parametrize("fn, error, match", [c[1:] for c in WRONG_OBJECTS], ids=[c[0] for c in WRONG_OBJECTS])
def test_wrong_objects_are_refused(fn, error, match):
    assert_raises(fn, error, match)


UNKNOWN_OPTIONS = [
    ("axial_quadrature='gauss'", lambda: Model(MESH, SEC, axial_quadrature="gauss"), r"'gauss'.*|.*'gauss'"),
    ("axial_quadrature=('gaus', 3)", lambda: Model(MESH, SEC, axial_quadrature=("gaus", 3)),
     r"'gauss', 'lobatto', 'assumed', 'spline'; got 'gaus'"),
    ("axial_quadrature=('gauss', '3')", lambda: Model(MESH, SEC, axial_quadrature=("gauss", "3")), r"str '3'"),
    ("axial_quadrature=('gauss', 99)", lambda: Model(MESH, SEC, axial_quadrature=("gauss", 99)), r"1\.\.20, got 99"),
    ("bending_quadrature=('spline', 2)", lambda: Model(MESH, SEC, bending_quadrature=("spline", 2)),
     r"'spline'.*|.*'gauss', 'lobatto'"),
    ("bending_quadrature=None-pair", lambda: Model(MESH, SEC, bending_quadrature=(None, 3)), r"None"),
    ("joints='welded'", lambda: Model(MESH, SEC, joints="welded"), r"'rigid', 'hinge'; got 'welded'"),
    ("joints=None", lambda: Model(MESH, SEC, joints=None), r"None"),
    ("c2='yes'", lambda: Model(MESH, SEC, c2="yes"), r"str 'yes'"),
    ("relative_strain=1", lambda: Model(MESH, SEC, relative_strain=1), r"int 1"),
    ("axial_blend='on'", lambda: Model(MESH, SEC, axial_blend="on"), r"'on'"),
    ("straight order=4", lambda: CableMesh.straight(1.0, 2, order=4), r"4"),
    ("straight order='3'", lambda: CableMesh.straight(1.0, 2, order="3"), r"'3'"),
    ("fit order=True", lambda: ancf.fit(LINE, [0.0, 1.0], order=True), r"True"),
    ("fit c2='no'", lambda: ancf.fit(LINE, [0.0, 1.0], c2="no"), r"str 'no'"),
    ("interpolate c2=1", lambda: ancf.interpolate([0, 1], np.zeros((2, 3)), np.ones((2, 3)), c2=1), r"int 1"),
    ("from_bspline order=4", lambda: ancf.from_bspline(SPLINE, order=4), r"got 4"),
    ("from_bspline order='5'", lambda: ancf.from_bspline(SPLINE, order="5"), r"'5'"),
    ("to_bspline reduce='no'", lambda: ancf.to_bspline(MESH, reduce="no"), r"'no'"),
    ("evaluate der=6", lambda: MESH.evaluate(1.0, der=6), r"0\.\.5, got 6"),
    ("evaluate der=-1", lambda: MESH.evaluate(1.0, der=-1), r"got -1"),
    ("BSplineSurface degree 1.5", lambda: BSplineSurface(T01, T01, 1.5, 1, np.zeros((2, 2, 3))), r"1\.5"),
]


@pytest.mark.parametrize("fn, match", [c[1:] for c in UNKNOWN_OPTIONS], ids=[c[0] for c in UNKNOWN_OPTIONS])
def test_unknown_options_name_the_value(fn, match):
    assert_raises(fn, AncfError, match)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.one_of(st.text(max_size=6), st.booleans(), st.none(), st.complex_numbers(allow_nan=False),
                 st.lists(st.one_of(st.floats(), st.text(max_size=3)), min_size=1, max_size=3)
                 .filter(lambda v: any(isinstance(a, str) for a in v))))
def test_random_non_real_values_never_leak_foreign_errors(value):
    """Every taker of SCALAR_TAKERS raises its package error (never TypeError & co.)."""
    if isinstance(value, complex) and value.imag == 0:
        value = complex(value.real, 1.0)
    for name, (fn, error) in SCALAR_TAKERS.items():
        try:
            fn(value)
        except AncfError:
            continue
        raise AssertionError(f"{name} accepted {value!r}")


# ================================================================ rule 3: no non-finite output
NON_FINITE_SOURCES = [
    ("span overflows", lambda: mesh_x([-1.7e308, 1.7e308]), MeshError, r"1\.7e\+308"),
    ("x beyond 1e150", lambda: mesh_x([0.0, 1e200]), MeshError, r"1e\+200"),
    ("subnormal element", lambda: mesh_x([0.0, 1e-320, 1.0]), MeshError, r"1e-320"),
    ("element below 1e-13 of span", lambda: mesh_x([0.0, 1e-14, 1.0]), MeshError, r"1e-14"),
    ("nodal vector 1e200", lambda: CableMesh([0, 1], [[0, 0, 0], [1e200, 0, 0]], np.ones((2, 3))), MeshError, r"1e\+200"),
    ("to_bspline rel=nan", lambda: ancf.to_bspline(MESH, rel=math.nan), BSplineError, r"rel.*nan"),
    ("to_bspline rel=-1", lambda: ancf.to_bspline(MESH, rel=-1.0), BSplineError, r"rel.*-1\.0"),
    ("to_bspline rel=inf", lambda: ancf.to_bspline(MESH, rel=math.inf), BSplineError, r"rel.*inf"),
    ("from_bspline tol=nan", lambda: ancf.from_bspline(SPLINE, tol=math.nan), BSplineError, r"tol.*nan"),
    ("from_bspline tol=0", lambda: ancf.from_bspline(SPLINE, tol=0.0), BSplineError, r"tol.*0\.0"),
    ("fit complex curve", lambda: ancf.fit(lambda x, nu: (1 + 1j) * LINE(x, nu), [0.0, 0.5, 1.0]),
     ParameterError, r"complex.*0\.5\+0\.5j|complex"),
    ("fit complex with zero imaginary part", lambda: ancf.fit(lambda x, nu: LINE(x, nu).astype(complex), [0.0, 1.0]),
     ParameterError, r"complex"),
    ("fit curve NaN", lambda: ancf.fit(lambda x, nu: LINE(x, nu) * np.where(x > 0.4, np.nan, 1.0)[:, None],
                                       [0.0, 0.5, 1.0]), ParameterError, r"x = 0\.5"),
    ("Section E*A overflows", lambda: Section(E=1e300, A=1e300, I=1.0, rho=1.0), ParameterError, r"E A = 1e\+300"),
    ("Section E*I underflows", lambda: Section(E=1e-200, A=1.0, I=1e-200, rho=1.0), ParameterError, r"E I"),
    ("shape_functions L=1e-320", lambda: ancf.Cable5.shape_functions([0.5], 1e-320, 5), ParameterError, r"1e-320"),
]


@pytest.mark.parametrize("fn, error, match", [c[1:] for c in NON_FINITE_SOURCES],
                         ids=[c[0] for c in NON_FINITE_SOURCES])
def test_inputs_that_would_give_non_finite_numbers_are_refused(fn, error, match):
    assert_raises(fn, error, match)


@settings(max_examples=80, deadline=None)
@given(st.lists(st.floats(min_value=-1e300, max_value=1e300), min_size=2, max_size=6),
       st.integers(min_value=0, max_value=3))
def test_accepted_meshes_evaluate_finitely(xs, der):
    """Any mesh accepted from finite parameters evaluates to finite numbers everywhere."""
    x = np.sort(np.asarray(xs))
    if np.unique(x).size < 2:
        return
    x = np.unique(x)
    try:
        mesh = mesh_x(x)
    except MeshError:
        return
    s = np.linspace(0.0, 1.0, 7)
    e = np.repeat(np.arange(mesh.n_elements), s.size)
    val = mesh.evaluate_element(e, np.tile(s, mesh.n_elements), der)
    assert np.isfinite(val).all()
    pts = mesh.evaluate(np.linspace(x[0], x[-1], 9), der)
    assert np.isfinite(pts).all()
    # the straight line r(x) = (x, 0, 0) is reproduced by the cubic Hermite elements
    if der == 0:
        xq = mesh.element_starts + 0.5 * mesh.element_lengths
        np.testing.assert_allclose(mesh.evaluate(xq)[:, 0], xq, rtol=1e-12, atol=0.0)


def test_short_element_limit_is_relative_and_accepts_fine_meshes():
    """The shortest-element rule refuses only lengths below 1e-13 of the span: a mesh with an
    element of 1e-12 of the span is a valid (if ill-conditioned) mesh and still exact."""
    m = mesh_x([0.0, 0.5, 0.5 + 1e-12, 1.0])
    np.testing.assert_allclose(m.evaluate([0.25, 0.5 + 5e-13, 0.75])[:, 0], [0.25, 0.5 + 5e-13, 0.75],
                               rtol=1e-12)


# ================================================================ rule 4: messages name values
NAMED = [
    ("evaluate(None)", lambda: MESH.evaluate(None), MeshError, r"None"),
    ("evaluate NaN index", lambda: MESH.evaluate([0.5, 1.0, math.nan]), MeshError, r"nan.*index 2"),
    ("evaluate outside", lambda: MESH.evaluate(2.5), MeshError, r"2\.5.*\[0\.0, 2\.0\]"),
    ("xi outside [0, 1]", lambda: MESH.evaluate_element(1, [0.5, 1.25]), MeshError, r"1\.25.*index 1"),
    ("xi NaN", lambda: MESH.evaluate_element(1, math.nan), MeshError, r"nan"),
    ("element index", lambda: MESH.evaluate_element(7, 0.5), MeshError, r"7"),
    ("element index float", lambda: MESH.evaluate_element(1.0, 0.5), MeshError, r"float64|1\.0"),
    ("from_bspline NaN coefficient", lambda: ancf.from_bspline(
        BSpline(SPLINE.t, np.where(np.arange(SPLINE.c.size).reshape(SPLINE.c.shape) == 4, np.nan, SPLINE.c), 3)),
     BSplineError, r"c\[1, 1\] = nan.*control point 1.*component y"),
    ("from_bspline NaN knot", lambda: ancf.from_bspline(BSpline(np.r_[0.0, 0, 0, 0, 1, 1, 1, 1], np.ones((4, 3)), 3)
                                                        .__class__.construct_fast(np.r_[0.0, 0, 0, 0, np.nan, 1, 1, 1, 1], np.ones((5, 3)), 3)),
     BSplineError, r"t\[4\] = nan"),
    ("from_bspline decreasing knots", lambda: ancf.from_bspline(BSpline.construct_fast(
        np.r_[0.0, 0, 0, 0, 0.7, 0.3, 1, 1, 1, 1], np.ones((6, 3)), 3)), BSplineError, r"t\[5\] = 0\.3 < t\[4\] = 0\.7"),
    ("RationalBSpline weight", lambda: ancf.RationalBSpline(SPLINE, np.r_[1.0, -2.0, np.ones(SPLINE.c.shape[0] - 2)]),
     BSplineError, r"weights\[1\] = -2\.0"),
    ("surface knot NaN", lambda: BSplineSurface(np.r_[0.0, 0, np.nan, 1], T01, 1, 1, np.zeros((2, 2, 3))),
     BSplineError, r"knots_u\[2\] = nan"),
    ("surface control inf", lambda: BSplineSurface(T01, T01, 1, 1, np.where(np.arange(12).reshape(2, 2, 3) == 5, np.inf, 0.0)),
     BSplineError, r"control\[0, 1, 2\] = inf"),
    ("surface weight", lambda: BSplineSurface(T01, T01, 1, 1, np.zeros((2, 2, 3)), [[1, 1], [1, 0]]),
     BSplineError, r"weights\[1, 1\] = 0\.0"),
    ("surface u NaN", lambda: SURF([0.5, math.nan], 0.5), BSplineError, r"nan.*index 1"),
    ("mesh x NaN", lambda: CableMesh([0.0, math.nan], np.zeros((2, 3)), np.ones((2, 3))), MeshError, r"nan"),
    ("mesh x decreasing", lambda: mesh_x([0.0, 2.0, 1.0]), MeshError, r"x\[2\] = 1\.0 < x\[1\] = 2\.0"),
    ("interpolate x NaN", lambda: ancf.interpolate([0.0, math.nan], np.zeros((2, 3)), np.ones((2, 3))), MeshError,
     r"x\[1\] = nan"),
    ("straight length -1", lambda: CableMesh.straight(-1.0, 3), MeshError, r"-1\.0"),
    ("straight n_elements 0", lambda: CableMesh.straight(1.0, 0), MeshError, r"got 0"),
    ("Section E numpy", lambda: Section(E=np.float64(-5.0), A=1.0, I=1.0, rho=1.0), ParameterError, r"-5\.0"),
    ("Model.node out of range", lambda: model().point_force(np.int64(99), [0, 0, 1.0]), ParameterError, r"node 99"),
    ("Model.fix dof", lambda: model().fix([1000]), ParameterError, r"dof 1000"),
    ("gravity -9.81", lambda: model().gravity(-9.81), ParameterError, r"-9\.81"),
]


@pytest.mark.parametrize("fn, error, match", [c[1:] for c in NAMED], ids=[c[0] for c in NAMED])
def test_messages_name_the_actual_value(fn, error, match):
    assert_raises(fn, error, match)


@pytest.mark.parametrize("fn", ["strain_energy", "elastic_forces"])
def test_forces_refuse_a_non_finite_state_naming_the_index(fn):
    model = ancf.Model(ancf.CableMesh.straight(1.0, 2),
                       ancf.Section.rectangle(0.1, 0.1, E=2e11, nu=0.3, rho=7800.0))
    q = model.mesh.q.copy()
    q[4] = np.inf
    with pytest.raises(ancf.ParameterError, match="index 4"):
        getattr(ancf.forces, fn)(model, q)
