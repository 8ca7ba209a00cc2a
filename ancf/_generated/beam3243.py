"""Generated shape functions of the ANCF element ``beam3243``. Do not edit.

generator: ancf._symbolic.beam3243 (python -m ancf._symbolic.beam3243)
sympy: 1.14.0
derivation sha256: 68430e741eddbe8f326b717eb125cfb0acfd4bd5ddafc9d3c2d2f7669a07f612
"""

N_FUNCTIONS = 8
MONOMIAL = (0, 0, 1, 2, 0, 0, 1, 2)


def beam3243_axial(xi, L, der, out):
    """Write the 8 axial factors a_k (der=0) or their der-th x-derivative at xi into out."""
    if der == 0:
        out[0] = xi**2*(2*xi - 3) + 1
        out[1] = xi*(L + xi*(L*xi - 2*L))
        out[2] = 1 - xi
        out[3] = 1 - xi
        out[4] = xi**2*(3 - 2*xi)
        out[5] = xi**2*(L*xi - L)
        out[6] = xi
        out[7] = xi
    elif der == 1:
        out[0] = xi*(6*xi/L - 6/L)
        out[1] = xi*(3*xi - 4) + 1
        out[2] = -1/L
        out[3] = -1/L
        out[4] = xi*(-6*xi/L + 6/L)
        out[5] = xi*(3*xi - 2)
        out[6] = 1/L
        out[7] = 1/L
    elif der == 2:
        out[0] = 12*xi/L**2 - 6/L**2
        out[1] = 6*xi/L - 4/L
        out[2] = 0
        out[3] = 0
        out[4] = -12*xi/L**2 + 6/L**2
        out[5] = 6*xi/L - 2/L
        out[6] = 0
        out[7] = 0
    elif der == 3:
        out[0] = 12/L**3
        out[1] = 6/L**2
        out[2] = 0
        out[3] = 0
        out[4] = -12/L**3
        out[5] = 6/L**2
        out[6] = 0
        out[7] = 0
    else:
        for i in range(8):
            out[i] = 0.0


def beam3243_shape(xi, L, der, out):
    """Write the 8 centreline shape functions (y = z = 0) (der=0) or their der-th x-derivative at xi into out."""
    if der == 0:
        out[0] = xi**2*(2*xi - 3) + 1
        out[1] = xi*(L + xi*(L*xi - 2*L))
        out[2] = 0
        out[3] = 0
        out[4] = xi**2*(3 - 2*xi)
        out[5] = xi**2*(L*xi - L)
        out[6] = 0
        out[7] = 0
    elif der == 1:
        out[0] = xi*(6*xi/L - 6/L)
        out[1] = xi*(3*xi - 4) + 1
        out[2] = 0
        out[3] = 0
        out[4] = xi*(-6*xi/L + 6/L)
        out[5] = xi*(3*xi - 2)
        out[6] = 0
        out[7] = 0
    elif der == 2:
        out[0] = 12*xi/L**2 - 6/L**2
        out[1] = 6*xi/L - 4/L
        out[2] = 0
        out[3] = 0
        out[4] = -12*xi/L**2 + 6/L**2
        out[5] = 6*xi/L - 2/L
        out[6] = 0
        out[7] = 0
    elif der == 3:
        out[0] = 12/L**3
        out[1] = 6/L**2
        out[2] = 0
        out[3] = 0
        out[4] = -12/L**3
        out[5] = 6/L**2
        out[6] = 0
        out[7] = 0
    else:
        for i in range(8):
            out[i] = 0.0


def beam3243_axial_mass(L, out):
    """Write L * int_0^1 a_k a_l dxi, shape (8, 8), into out."""
    out[0, 0] = (13/35)*L
    out[0, 1] = (11/210)*L**2
    out[0, 2] = (7/20)*L
    out[0, 3] = (7/20)*L
    out[0, 4] = (9/70)*L
    out[0, 5] = -13/420*L**2
    out[0, 6] = (3/20)*L
    out[0, 7] = (3/20)*L
    out[1, 0] = (11/210)*L**2
    out[1, 1] = (1/105)*L**3
    out[1, 2] = (1/20)*L**2
    out[1, 3] = (1/20)*L**2
    out[1, 4] = (13/420)*L**2
    out[1, 5] = -1/140*L**3
    out[1, 6] = (1/30)*L**2
    out[1, 7] = (1/30)*L**2
    out[2, 0] = (7/20)*L
    out[2, 1] = (1/20)*L**2
    out[2, 2] = (1/3)*L
    out[2, 3] = (1/3)*L
    out[2, 4] = (3/20)*L
    out[2, 5] = -1/30*L**2
    out[2, 6] = (1/6)*L
    out[2, 7] = (1/6)*L
    out[3, 0] = (7/20)*L
    out[3, 1] = (1/20)*L**2
    out[3, 2] = (1/3)*L
    out[3, 3] = (1/3)*L
    out[3, 4] = (3/20)*L
    out[3, 5] = -1/30*L**2
    out[3, 6] = (1/6)*L
    out[3, 7] = (1/6)*L
    out[4, 0] = (9/70)*L
    out[4, 1] = (13/420)*L**2
    out[4, 2] = (3/20)*L
    out[4, 3] = (3/20)*L
    out[4, 4] = (13/35)*L
    out[4, 5] = -11/210*L**2
    out[4, 6] = (7/20)*L
    out[4, 7] = (7/20)*L
    out[5, 0] = -13/420*L**2
    out[5, 1] = -1/140*L**3
    out[5, 2] = -1/30*L**2
    out[5, 3] = -1/30*L**2
    out[5, 4] = -11/210*L**2
    out[5, 5] = (1/105)*L**3
    out[5, 6] = -1/20*L**2
    out[5, 7] = -1/20*L**2
    out[6, 0] = (3/20)*L
    out[6, 1] = (1/30)*L**2
    out[6, 2] = (1/6)*L
    out[6, 3] = (1/6)*L
    out[6, 4] = (7/20)*L
    out[6, 5] = -1/20*L**2
    out[6, 6] = (1/3)*L
    out[6, 7] = (1/3)*L
    out[7, 0] = (3/20)*L
    out[7, 1] = (1/30)*L**2
    out[7, 2] = (1/6)*L
    out[7, 3] = (1/6)*L
    out[7, 4] = (7/20)*L
    out[7, 5] = -1/20*L**2
    out[7, 6] = (1/3)*L
    out[7, 7] = (1/3)*L


def beam3243_axial_load(L, out):
    """Write L * int_0^1 N_k dxi (axial factors)."""
    out[0] = (1/2)*L
    out[1] = (1/12)*L**2
    out[2] = (1/2)*L
    out[3] = (1/2)*L
    out[4] = (1/2)*L
    out[5] = -1/12*L**2
    out[6] = (1/2)*L
    out[7] = (1/2)*L


def beam3243_load(L, out):
    """Write L * int_0^1 N_k dxi (centreline)."""
    out[0] = (1/2)*L
    out[1] = (1/12)*L**2
    out[2] = 0
    out[3] = 0
    out[4] = (1/2)*L
    out[5] = -1/12*L**2
    out[6] = 0
    out[7] = 0


def beam3243_mass(L, out):
    """Write the centreline mass factors L * int_0^1 N_k N_l dxi (zero rows for r_y, r_z)."""
    out[0, 0] = (13/35)*L
    out[0, 1] = (11/210)*L**2
    out[0, 2] = 0
    out[0, 3] = 0
    out[0, 4] = (9/70)*L
    out[0, 5] = -13/420*L**2
    out[0, 6] = 0
    out[0, 7] = 0
    out[1, 0] = (11/210)*L**2
    out[1, 1] = (1/105)*L**3
    out[1, 2] = 0
    out[1, 3] = 0
    out[1, 4] = (13/420)*L**2
    out[1, 5] = -1/140*L**3
    out[1, 6] = 0
    out[1, 7] = 0
    out[2, 0] = 0
    out[2, 1] = 0
    out[2, 2] = 0
    out[2, 3] = 0
    out[2, 4] = 0
    out[2, 5] = 0
    out[2, 6] = 0
    out[2, 7] = 0
    out[3, 0] = 0
    out[3, 1] = 0
    out[3, 2] = 0
    out[3, 3] = 0
    out[3, 4] = 0
    out[3, 5] = 0
    out[3, 6] = 0
    out[3, 7] = 0
    out[4, 0] = (9/70)*L
    out[4, 1] = (13/420)*L**2
    out[4, 2] = 0
    out[4, 3] = 0
    out[4, 4] = (13/35)*L
    out[4, 5] = -11/210*L**2
    out[4, 6] = 0
    out[4, 7] = 0
    out[5, 0] = -13/420*L**2
    out[5, 1] = -1/140*L**3
    out[5, 2] = 0
    out[5, 3] = 0
    out[5, 4] = -11/210*L**2
    out[5, 5] = (1/105)*L**3
    out[5, 6] = 0
    out[5, 7] = 0
    out[6, 0] = 0
    out[6, 1] = 0
    out[6, 2] = 0
    out[6, 3] = 0
    out[6, 4] = 0
    out[6, 5] = 0
    out[6, 6] = 0
    out[6, 7] = 0
    out[7, 0] = 0
    out[7, 1] = 0
    out[7, 2] = 0
    out[7, 3] = 0
    out[7, 4] = 0
    out[7, 5] = 0
    out[7, 6] = 0
    out[7, 7] = 0
