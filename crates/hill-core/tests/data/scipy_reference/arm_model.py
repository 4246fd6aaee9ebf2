"""The elbow-arm scenario written out from the reference texts alone, for SciPy.

An independent implementation of docs/reference/model.md#evaluation-order (steps
1-10, and the derived constants) and docs/reference/arm-scenario.md#arm-mechanics
(Eq. 20, the path polynomials, the initial static equilibrium), in plain Python
floats. It shares
no code with hill: `make_reference.py` checks it against the authors' golden
rows (crates/hill-core/tests/data/golden/mtc_reference.csv) before it integrates the arm with
SciPy's ``solve_ivp``, and the Rust tests in crates/hill-core/tests/arm_scipy.rs
compare hill's arm runs with the values it writes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from scipy.optimize import brentq


@dataclass(frozen=True)
class Muscle:
    """The parameter table of docs/reference/model.md#muscle-parameters (SI units) and the
    derived constants."""

    F_max: float
    l_CEopt: float
    l_SEE0: float
    DeltaF_SEE0: float
    DeltaW_des: float = 0.35
    DeltaW_asc: float = 0.35
    v_des: float = 1.5
    v_asc: float = 3.0
    A_rel0: float = 0.25
    B_rel0: float = 2.25
    S_e: float = 2.0
    F_e: float = 1.5
    L_PEE0: float = 0.9
    v_PEE: float = 2.5
    F_PEE: float = 2.0
    DeltaU_nll: float = 0.0425
    DeltaU_l: float = 0.017
    D_SE: float = 0.3
    R_SE: float = 0.01

    @property
    def l_PEE0(self) -> float:
        return self.L_PEE0 * self.l_CEopt

    @property
    def K_PEE(self) -> float:
        return self.F_PEE * self.F_max / (self.l_CEopt * (self.DeltaW_des + 1 - self.L_PEE0)) ** self.v_PEE

    @property
    def d_se_max(self) -> float:
        return self.D_SE * self.F_max * self.A_rel0 / (self.l_CEopt * self.B_rel0)

    @property
    def l_nll(self) -> float:
        return (1 + self.DeltaU_nll) * self.l_SEE0

    @property
    def v_SEE(self) -> float:
        return self.DeltaU_nll / self.DeltaU_l


FLEXOR = Muscle(F_max=1420.0, l_CEopt=0.092, l_SEE0=0.172, DeltaF_SEE0=568.0)
EXTENSOR = Muscle(F_max=1550.0, l_CEopt=0.093, l_SEE0=0.187, DeltaF_SEE0=620.0)


def f_isom(m: Muscle, l_ce: float) -> float:
    """Eq. 2, descending-limb constants at and above l_CE,opt."""
    w, v = (m.DeltaW_des, m.v_des) if l_ce >= m.l_CEopt else (m.DeltaW_asc, m.v_asc)
    return math.exp(-abs((l_ce / m.l_CEopt - 1) / w) ** v)


def f_pee(m: Muscle, l_ce: float) -> float:
    """Eq. 12."""
    return 0.0 if l_ce < m.l_PEE0 else m.K_PEE * (l_ce - m.l_PEE0) ** m.v_PEE


def f_see(m: Muscle, l_se: float) -> float:
    """Eq. 14 with the derived K_SEE,nl, K_SEE,l and nu_SEE."""
    if l_se <= m.l_SEE0:
        return 0.0
    if l_se < m.l_nll:
        k_nl = m.DeltaF_SEE0 / (m.DeltaU_nll * m.l_SEE0) ** m.v_SEE
        return k_nl * (l_se - m.l_SEE0) ** m.v_SEE
    k_l = m.DeltaF_SEE0 / (m.DeltaU_l * m.l_SEE0)
    return m.DeltaF_SEE0 + k_l * (l_se - m.l_nll)


def evaluate(m: Muscle, l_ce: float, l_mtc: float, dl_mtc: float, q: float, eccentric: bool):
    """docs/reference/model.md#evaluation-order steps 1-10: return (dot_l_CE, F_MTC, F_CE)."""
    fi, fp, fs = f_isom(m, l_ce), f_pee(m, l_ce), f_see(m, abs(l_mtc - l_ce))
    a = m.A_rel0 * (1.0 if l_ce < m.l_CEopt else fi) * (1 + 3 * q) / 4
    b = m.B_rel0 * (3 + 4 * q) / 7

    def root(a: float, b: float, sign: float) -> float:
        d0 = m.l_CEopt * b * m.d_se_max * (m.R_SE + (1 - m.R_SE) * (q * fi + fp / m.F_max))
        c2 = m.d_se_max * (m.R_SE - (a - fp / m.F_max) * (1 - m.R_SE))
        c1 = -(c2 * dl_mtc + d0 + fs - fp + m.F_max * a)
        c0 = d0 * dl_mtc + m.l_CEopt * b * (fs - fp - m.F_max * q * fi)
        disc = c1 * c1 - 4 * c2 * c0
        return 0.0 if disc < 0 else (-c1 + sign * math.sqrt(disc)) / (2 * c2)

    v = root(a, b, -1.0)
    if eccentric and v > 0:
        a, b = -m.F_e * q * fi, b * q * fi * (1 - m.F_e) / (m.S_e * (q * fi + a))
        v = root(a, b, 1.0)
    f_ce = m.F_max * ((q * fi + a) / (1 - v / (m.l_CEopt * b)) - a)
    f_sde = m.d_se_max * ((1 - m.R_SE) * (f_ce + fp) / m.F_max + m.R_SE) * (dl_mtc - v)
    return v, fs + f_sde, f_ce


def equilibrium(m: Muscle, l_mtc: float, q: float) -> float:
    """Section 2.6 step 1: q F_isom F_max + F_PEE = F_SEE on (0, l_MTC)."""
    g = lambda l: q * f_isom(m, l) * m.F_max + f_pee(m, l) - f_see(m, l_mtc - l)  # noqa: E731
    return brentq(g, 1e-9, l_mtc - 1e-12, xtol=1e-17, rtol=8.9e-16, maxiter=500)


@dataclass(frozen=True)
class Arm:
    """The defaults of docs/reference/arm-scenario.md#arm-field-names; `eccentric=False` is the
    previous model."""

    eccentric: bool
    inertia: float = 0.05
    q_flex: float = 0.66
    q_ext: float = 0.12
    phi0_deg: float = 45.0
    target_deg: float = 134.0  # phi_des_deg - reach_tol_deg
    flex: tuple = (0.286, -0.014, -0.00396)
    ext: tuple = (0.2260, 0.025, 0.0)

    def muscles(self):
        return ((FLEXOR, self.flex, self.q_flex), (EXTENSOR, self.ext, self.q_ext))

    def y0(self) -> list[float]:
        phi = math.radians(self.phi0_deg)
        l = [equilibrium(m, c[0] + c[1] * phi + c[2] * phi * phi, q) for m, c, q in self.muscles()]
        return [phi, 0.0, *l]

    def rhs(self, t: float, y) -> list[float]:
        """Eq. 20: I phi'' = r_flex F_flex + r_ext F_ext with r = -dl_MTC/dphi."""
        phi, omega = float(y[0]), float(y[1])
        torque, rates = 0.0, []
        for (m, c, q), l_ce in zip(self.muscles(), (float(y[2]), float(y[3]))):
            l_mtc = c[0] + c[1] * phi + c[2] * phi * phi
            dl = c[1] + 2 * c[2] * phi
            v, f_mtc, _ = evaluate(m, l_ce, l_mtc, dl * omega, q, self.eccentric)
            torque += -dl * f_mtc
            rates.append(v)
        return [omega, torque / self.inertia, *rates]
