"""The paper's smoothed first-order series (A8), (A10) of a two-wing heave-pitch model, computed
independently of flapbody on truncated Taylor polynomials (jets) about hover.

Used by scripts/paper_eq20.py (--coupled). The model is that of docs/theory/MODEL.md: body on a
vertical slider with pitch theta (nose up), two mirror-image wings flapping about the body z axis
through the centre of mass, each a rigid plate with the mass properties of the model file, the
wing pitch on the branch eta = alpha_m (sigma = +1) or pi - alpha_m (sigma = -1), and the strip
loads (M5) with the branch speed (M7), force at p c and velocity at a c behind the leading edge.
The equations are Lagrange's: M(q) u-dot + c(q, u) = Q_aero + Q_gravity + B tau, with c from the
Christoffel symbols of M. Everything is a polynomial in x = (z, theta, phi_L, phi_R, w,
theta-dot, phi_L-dot, phi_R-dot) truncated above total degree 3: enough for A = D Lambda_1 at
x = 0, since Lambda_1 needs second derivatives of Z and Y. Span integrals are exact: each strip
quantity is a polynomial in (r, c) (r^k c^l, k <= 3, l <= 4), fitted on a grid of (r, c) values
and integrated with the chord moments I_kl of (M2).

The options drop one ingredient at a time (`terms`), which locates the body-coupling entries:
"no_smoothed_Y" smooths Z only, "no_mixed" drops the branch combinations in which the wings sit
on different branches, "paper_pitch_row" writes the pitch equation as the paper's eq. 2 does
(row (0, 0, I_yb) of M, aerodynamic moment only: no wing inertia, Coriolis or gravity terms).
"""
import itertools
import math

import numpy as np


def beta_fn(a, b):  # the Beta function for positive arguments (no scipy needed)
    return math.exp(math.lgamma(a) + math.lgamma(b) - math.lgamma(a + b))

# (r, c) fitting grid: the strip quantities are polynomials of degree 3 in r and 4 in c, so
# any 4 x 5 grid fits them exactly; nodes symmetric about 0 keep the fit well conditioned.
RS, CS = [-1.0, -1.0 / 3.0, 1.0 / 3.0, 1.0], [-1.0, -0.5, 0.0, 0.5, 1.0]
NV = 8  # z, theta, phi_L, phi_R, w, theta-dot, phi_L-dot, phi_R-dot
DEG = 3
MONOMIALS = [e for d in range(DEG + 1) for e in itertools.product(range(d + 1), repeat=NV)
             if sum(e) == d]
INDEX = {e: i for i, e in enumerate(MONOMIALS)}
NM = len(MONOMIALS)


def _product_table():
    ii, jj, kk = [], [], []
    for i, a in enumerate(MONOMIALS):
        for j, b in enumerate(MONOMIALS):
            if sum(a) + sum(b) <= DEG:
                ii.append(i)
                jj.append(j)
                kk.append(INDEX[tuple(x + y for x, y in zip(a, b))])
    return np.array(ii), np.array(jj), np.array(kk)


PI, PJ, PK = _product_table()


def _derivative_table(v):
    src, dst, fac = [], [], []
    for i, e in enumerate(MONOMIALS):
        if e[v] > 0:
            d = list(e)
            d[v] -= 1
            src.append(i)
            dst.append(INDEX[tuple(d)])
            fac.append(e[v])
    return np.array(src), np.array(dst), np.array(fac, dtype=float)


DTAB = [_derivative_table(v) for v in range(NV)]


class Jet:
    """A polynomial in x truncated above degree DEG."""

    __slots__ = ["c"]

    def __init__(self, c=None):
        self.c = np.zeros(NM) if c is None else c

    @staticmethod
    def const(v):
        j = Jet()
        j.c[0] = v
        return j

    @staticmethod
    def var(v):
        j = Jet()
        j.c[INDEX[tuple(1 if k == v else 0 for k in range(NV))]] = 1.0
        return j

    def __add__(self, o):
        return Jet(self.c + (o.c if isinstance(o, Jet) else _const(o)))

    __radd__ = __add__

    def __sub__(self, o):
        return Jet(self.c - (o.c if isinstance(o, Jet) else _const(o)))

    def __rsub__(self, o):
        return Jet(_const(o) - self.c)

    def __neg__(self):
        return Jet(-self.c)

    def __mul__(self, o):
        if not isinstance(o, Jet):
            return Jet(self.c * o)
        out = np.zeros(NM)
        np.add.at(out, PK, self.c[PI] * o.c[PJ])
        return Jet(out)

    __rmul__ = __mul__

    def __truediv__(self, o):
        return Jet(self.c / o)

    def d(self, v):
        src, dst, fac = DTAB[v]
        out = np.zeros(NM)
        np.add.at(out, dst, self.c[src] * fac)
        return Jet(out)

    def linear(self):
        return np.array([self.c[INDEX[tuple(1 if k == v else 0 for k in range(NV))]]
                         for v in range(NV)])


def _const(v):
    a = np.zeros(NM)
    a[0] = v
    return a


def jsin(x):  # x a jet without constant term
    return x - x * x * x / 6.0


def jcos(x):
    return 1.0 - x * x / 2.0


def vec(*a):
    return [x if isinstance(x, Jet) else Jet.const(x) for x in a]


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def matvec(R, v):
    return [R[i][0] * v[0] + R[i][1] * v[1] + R[i][2] * v[2] for i in range(3)]


def matTvec(R, v):
    return [R[0][i] * v[0] + R[1][i] * v[1] + R[2][i] * v[2] for i in range(3)]


def matmul(A, B):
    return [[A[i][0] * B[0][j] + A[i][1] * B[1][j] + A[i][2] * B[2][j] for j in range(3)]
            for i in range(3)]


def ry(s, c):  # rotation about y by an angle with sine s, cosine c
    return [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]


def rz(s, c):
    return [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]


def as_jets(R):
    return [[x if isinstance(x, Jet) else Jet.const(x) for x in row] for row in R]


class WingKinematics:
    """One wing (left-wing formulas; the right wing is its mirror image with its own phi)."""

    def __init__(self, iphi, sigma, alpha_m):
        th, ph = Jet.var(1), Jet.var(iphi)
        s_eta, c_eta = math.sin(alpha_m), sigma * math.cos(alpha_m)
        self.RGB = as_jets(ry(-jsin(th), jcos(th)))  # pitch about -y: Ry(-theta)
        RBS = as_jets(rz(-jsin(ph), jcos(ph)))        # flap about -z: Rz(-phi)
        RSW = as_jets(ry(-s_eta, c_eta))              # wing pitch about -y_W: Ry(-eta)
        self.R = matmul(matmul(self.RGB, RBS), RSW)
        # Angular velocity per unit rate, in G: theta-dot (-y), phi-dot (-z_B).
        self.iphi, self.irate = iphi, iphi + 4
        self.omega_cols = {5: vec(0.0, -1.0, 0.0),
                           self.irate: matvec(self.RGB, vec(0.0, 0.0, -1.0))}
        self.e_s = vec(c_eta, 0.0, -s_eta)  # unit flapping direction in W (M7)

    def point_velocity_cols(self, pW):
        """d v / d u_j of the point with W coordinates pW, in G, for each velocity index j."""
        rp = matvec(self.R, pW)
        cols = {4: vec(0.0, 0.0, 1.0)}
        for j, om in self.omega_cols.items():
            cols[j] = cross(om, rp)
        return cols

    def omega_W_cols(self):
        return {j: matTvec(self.R, om) for j, om in self.omega_cols.items()}


def velocity(cols):
    v = vec(0.0, 0.0, 0.0)
    for j, col in cols.items():
        u = Jet.var(j)
        v = [v[k] + col[k] * u for k in range(3)]
    return v


def chord_moments(P):
    lam, gam, cb, R = P["lambda"], P["gamma"], P["c_bar"], P["R"]
    b = beta_fn(lam, gam)
    return {(k, l): 2 * (cb / b) ** l * R ** (k + 1) *
            beta_fn(k + l * (lam - 1) + 1, l * (gam - 1) + 1)
            for k in range(4) for l in range(5)}


def aero_forces(P, kin, sigma, I):
    """Generalized aerodynamic forces of one wing (dict velocity index -> jet), exact in the span:
    the strip quantity is a polynomial in (r, c), fitted on a grid, then integrated."""
    rs, cs = RS, CS
    samples, rows = {}, []
    for r in rs:
        for c in cs:
            rows.append([r ** k * c ** l for k in range(4) for l in range(5)])
            pa = vec((P["x0"] - P["a"]) * c, r, 0.0)
            pp = vec((P["x0"] - P["p"]) * c, r, 0.0)
            vW = matTvec(kin.R, velocity(kin.point_velocity_cols(pa)))
            speed = sigma * dot(vW, kin.e_s)
            fW = vec(0.0, 0.0, -0.5 * P["rho"] * P["C_La"] * c * speed * vW[2])
            fG = matvec(kin.R, fW)
            for j, col in kin.point_velocity_cols(pp).items():
                samples.setdefault(j, []).append(dot(fG, col).c)
    V = np.array(rows)
    out = {}
    for j, vals in samples.items():
        coef = np.linalg.solve(V, np.array(vals))  # exact: polynomial data on a tensor grid
        total = np.zeros(NM)
        for idx, (k, l) in enumerate((k, l) for k in range(4) for l in range(5)):
            total += coef[idx] * I[(k, l)] / 2.0  # one wing: half of the both-wings moment
        out[j] = Jet(total)
    return out


def wing_mass_terms(P, kin):
    """This wing's mass-matrix entries (dict (i, j) of velocity indices -> jet) and gravity."""
    cg = vec(*P["wing_com"])
    vcols = kin.point_velocity_cols(cg)
    wcols = kin.omega_W_cols()
    I = P["wing_inertia"]
    M = {}
    for i, j in itertools.product(vcols, vcols):
        m = P["m_w"] * dot(vcols[i], vcols[j])
        if i in wcols and j in wcols:
            m = m + dot(wcols[i], matvec(as_jets(I), wcols[j]))
        M[(i, j)] = m
    grav = {j: P["m_w"] * (-P["g"]) * col[2] for j, col in vcols.items()}
    return M, grav


def branch_field(P, sigmas, I, terms):
    """Z and b of one branch combination: lists of 8 jets (positions then velocities)."""
    M = [[Jet() for _ in range(4)] for _ in range(4)]  # rows/cols: w, theta-dot, phiL-dot, phiR-dot
    Q = [Jet() for _ in range(4)]
    M[0][0] = M[0][0] + P["m_b"]
    M[1][1] = M[1][1] + P["I_yb"]
    Q[0] = Q[0] - P["m_b"] * P["g"]
    for wing, iphi in ((0, 2), (1, 3)):
        kin = WingKinematics(iphi, sigmas[wing], P["alpha_m"])
        Mw, grav = wing_mass_terms(P, kin)
        for (i, j), m in Mw.items():
            M[i - 4][j - 4] = M[i - 4][j - 4] + m
        for j, g in grav.items():
            Q[j - 4] = Q[j - 4] + g
        for j, f in aero_forces(P, kin, sigmas[wing], I).items():
            Q[j - 4] = Q[j - 4] + f
    # Christoffel terms: c_i = sum_jk (dM_ij/dq_k - 1/2 dM_jk/dq_i) u_j u_k.
    u = [Jet.var(4 + k) for k in range(4)]
    qv = [0, 1, 2, 3]  # position index of each velocity: w->z, theta-dot->theta, ...
    for i in range(4):
        ci = Jet()
        for j in range(4):
            for k in range(4):
                g = M[i][j].d(qv[k]) - 0.5 * M[j][k].d(qv[i])
                ci = ci + g * u[j] * u[k]
        Q[i] = Q[i] - ci
    if "paper_pitch_row" in terms:  # paper eq. 2: pitch row (0, 0, I_yb), aerodynamics only
        M[1] = [Jet(), Jet.const(P["I_yb"]), Jet(), Jet()]
        Q[1] = Jet()
        for wing, iphi in ((0, 2), (1, 3)):
            kin = WingKinematics(iphi, sigmas[wing], P["alpha_m"])
            Q[1] = Q[1] + aero_forces(P, kin, sigmas[wing], I)[5]
    Minv = series_inverse(M)
    acc = [sum((Minv[i][j] * Q[j] for j in range(4)), Jet()) for i in range(4)]
    b = [sum((Minv[i][j] for j in (2, 3)), Jet()) for i in range(4)]
    Z = u + acc
    Y = [Jet(), Jet(), Jet(), Jet()] + b
    return Z, Y


def series_inverse(M):
    M_const = np.array([[M[i][j].c[0] for j in range(4)] for i in range(4)])
    M_const_inv = np.linalg.inv(M_const)
    N = [[M[i][j] - M_const[i, j] for j in range(4)] for i in range(4)]
    A = [[sum((N[i][k] * M_const_inv[k, j] for k in range(4)), Jet()) for j in range(4)]
         for i in range(4)]  # N M_const^-1
    term = [[Jet.const(M_const_inv[i, j]) for j in range(4)] for i in range(4)]
    total = [[term[i][j] for j in range(4)] for i in range(4)]
    for _ in range(DEG):  # M^-1 = M_const^-1 sum_k (-N M_const^-1)^k
        term = [[-sum((term[i][k] * A[k][j] for k in range(4)), Jet()) for j in range(4)]
                for i in range(4)]
        total = [[total[i][j] + term[i][j] for j in range(4)] for i in range(4)]
    return total


def bracket(V1, V2):
    """[V1, V2] = DV2 V1 - DV1 V2 (docs/theory/AVERAGING.md (A5))."""
    return [sum((V2[i].d(k) * V1[k] - V1[i].d(k) * V2[k] for k in range(NV)), Jet())
            for i in range(NV)]


def smoothed_jacobian(P, U, omega, n, terms=()):
    I = chord_moments(P)
    h = []
    for iv in (6, 7):
        x = Jet.var(iv) * n
        h.append((x - x * x * x / 3.0) * (2.0 / math.pi))
    Z, Y = [Jet() for _ in range(NV)], [Jet() for _ in range(NV)]
    for sL, sR in itertools.product((1, -1), repeat=2):
        if "no_mixed" in terms and sL != sR:
            continue
        weight = (1.0 + sL * h[0]) * (1.0 + sR * h[1]) / 4.0
        if "no_mixed" in terms:  # both wings on one branch, weighted by the mean h
            weight = (1.0 + sL * (h[0] + h[1]) / 2.0) / 2.0
        Zb, Yb = branch_field(P, (sL, sR), I, terms)
        Z = [Z[i] + weight * Zb[i] for i in range(NV)]
        wY = Jet.const(0.25 * (2.0 if "no_mixed" in terms else 1.0)) \
            if "no_smoothed_Y" in terms else weight
        Y = [Y[i] + wY * Yb[i] for i in range(NV)]
    YZ = bracket(Y, Z)
    YYZ = bracket(Y, YZ)
    coef = U * U / (4.0 * omega * omega)
    Lam = [Z[i] + coef * YYZ[i] for i in range(NV)]
    return np.array([L.linear() for L in Lam])


def symmetric_block(A):
    """Rows and columns (z, phi, theta, w, phi-dot, theta-dot), phi = (phi_L + phi_R)/2."""
    S = np.zeros((8, 6))  # full state from symmetric coordinates
    for col, rows in enumerate([[0], [2, 3], [1], [4], [6, 7], [5]]):
        S[rows, col] = 1.0
    T = np.zeros((6, 8))  # symmetric coordinates from the full state
    for row, cols in enumerate([[0], [2, 3], [1], [4], [6, 7], [5]]):
        T[row, cols] = 1.0 / len(cols)
    return T @ A @ S
