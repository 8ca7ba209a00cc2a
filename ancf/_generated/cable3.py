"""Generated shape functions of the ANCF element ``cable3``. Do not edit.

generator: ancf._symbolic.hermite (python -m ancf._symbolic)
sympy: 1.14.0
derivation sha256: 64703562ec0fb823737dbc40f46bac09ccb44d31dce5b37b60ed97b40b0ce998
"""

N_FUNCTIONS = 4

#: length order k_i of function i: N_i(xi; L) = L**k_i N_i(xi; 1)
LENGTH_ORDERS = (0, 1, 0, 1)
#: SHAPE_TABLE[der][i][j]: coefficient of xi**j of the der-th xi-derivative of N_i at
#: L = 1; the der-th x-derivative is L**(k_i - der) sum_j SHAPE_TABLE[der][i][j] xi**j
SHAPE_TABLE = (
    (
        (1.0, 0.0, -3.0, 2.0),
        (0.0, 1.0, -2.0, 1.0),
        (0.0, 0.0, 3.0, -2.0),
        (0.0, 0.0, -1.0, 1.0),
    ),
    (
        (0.0, -6.0, 6.0, 0.0),
        (1.0, -4.0, 3.0, 0.0),
        (0.0, 6.0, -6.0, 0.0),
        (0.0, -2.0, 3.0, 0.0),
    ),
    (
        (-6.0, 12.0, 0.0, 0.0),
        (-4.0, 6.0, 0.0, 0.0),
        (6.0, -12.0, 0.0, 0.0),
        (-2.0, 6.0, 0.0, 0.0),
    ),
    (
        (12.0, 0.0, 0.0, 0.0),
        (6.0, 0.0, 0.0, 0.0),
        (-12.0, 0.0, 0.0, 0.0),
        (6.0, 0.0, 0.0, 0.0),
    ),
    (
        (0.0, 0.0, 0.0, 0.0),
        (0.0, 0.0, 0.0, 0.0),
        (0.0, 0.0, 0.0, 0.0),
        (0.0, 0.0, 0.0, 0.0),
    ),
    (
        (0.0, 0.0, 0.0, 0.0),
        (0.0, 0.0, 0.0, 0.0),
        (0.0, 0.0, 0.0, 0.0),
        (0.0, 0.0, 0.0, 0.0),
    ),
)


def cable3_shape(xi, L, der, out):
    """Write the 4 shape functions (der=0) or their der-th x-derivative at xi into out."""
    if der == 0:
        out[0] = xi**2*(2*xi - 3) + 1
        out[1] = xi*(L + xi*(L*xi - 2*L))
        out[2] = xi**2*(3 - 2*xi)
        out[3] = xi**2*(L*xi - L)
    elif der == 1:
        out[0] = xi*(6*xi/L - 6/L)
        out[1] = xi*(3*xi - 4) + 1
        out[2] = xi*(-6*xi/L + 6/L)
        out[3] = xi*(3*xi - 2)
    elif der == 2:
        out[0] = 12*xi/L**2 - 6/L**2
        out[1] = 6*xi/L - 4/L
        out[2] = -12*xi/L**2 + 6/L**2
        out[3] = 6*xi/L - 2/L
    elif der == 3:
        out[0] = 12/L**3
        out[1] = 6/L**2
        out[2] = -12/L**3
        out[3] = 6/L**2
    elif der == 4:
        out[0] = 0
        out[1] = 0
        out[2] = 0
        out[3] = 0
    elif der == 5:
        out[0] = 0
        out[1] = 0
        out[2] = 0
        out[3] = 0
    else:
        for i in range(4):
            out[i] = 0.0


def cable3_mass(L, out):
    """Write L * int_0^1 N_i N_j dxi, shape (n, n), into out (multiply by rho*A)."""
    out[0, 0] = (13/35)*L
    out[0, 1] = (11/210)*L**2
    out[0, 2] = (9/70)*L
    out[0, 3] = -13/420*L**2
    out[1, 0] = (11/210)*L**2
    out[1, 1] = (1/105)*L**3
    out[1, 2] = (13/420)*L**2
    out[1, 3] = -1/140*L**3
    out[2, 0] = (9/70)*L
    out[2, 1] = (13/420)*L**2
    out[2, 2] = (13/35)*L
    out[2, 3] = -11/210*L**2
    out[3, 0] = -13/420*L**2
    out[3, 1] = -1/140*L**3
    out[3, 2] = -11/210*L**2
    out[3, 3] = (1/105)*L**3


def cable3_load(L, out):
    """Write L * int_0^1 N_i dxi (consistent load of a unit uniform line load)."""
    out[0] = (1/2)*L
    out[1] = (1/12)*L**2
    out[2] = (1/2)*L
    out[3] = -1/12*L**2
