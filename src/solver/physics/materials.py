"""Stored-energy functions of the layer (docs/theory.md, "Materials"), the one place that defines them.

    W(F) = 𝒲(I1) − μ ln J + (κ/2)(J − 1)²,   I1 = F:F + λ₃²,  J = det F · λ₃

for a 2D F with out-of-plane stretch λ₃: 1 in plane strain, the hoop stretch λ_θ = 1 + u_r/r
in axisymmetry (x = r, y = z); a 3D F has no λ₃ term. κ is the *first Lamé constant*,
κ = 2μν/(1 − 2ν) (not the bulk modulus). In the mixed u–p form the volumetric part is replaced
by the perturbed Lagrangian p(J − 1) − p²/(2κ), whose stationary point p = κ(J − 1) gives W
back. The elasticity solver, the J-integral and the phase field all take W (or W_mix) from
here. Units: μ, κ in MPa, W in MPa = mJ/mm³.

A new law is a subclass of `Material` with its own `psi_iso(I1)` (and `dpsi_iso`), its name in
`law`, the names of its own parameters in `parameters`, and an entry in `LAWS`.
"""

import math
import numbers
from dataclasses import dataclass

import ufl
from scipy.optimize import brentq

from ..errors import InputError


def log_extended(J, floor=None):
    """ln J, or with a `floor` J₀ > 0: ln J for J > J₀ and its second-order Taylor extension
    from J₀ below, which stays finite (and keeps growing as −ln does) for J ≤ 0. The phase
    field uses it so that fully broken cells, which carry no stress, may distort past J = 0
    without making the residual undefined; intact cells are still kept at J > 0 by the
    solver's inversion check."""
    if floor is None:
        return ufl.ln(J)
    d = J - floor
    return ufl.conditional(ufl.gt(J, floor), ufl.ln(ufl.max_value(J, floor)),
                           math.log(floor) + d / floor - d ** 2 / (2.0 * floor ** 2))


def dlog_extended(J, floor=None):
    """d/dJ of `log_extended`: 1/J, or with a `floor` J₀ the slope of its extension below J₀
    (floats or UFL)."""
    if floor is None:
        return 1.0 / J
    if isinstance(J, numbers.Real):
        return 1.0 / J if J > floor else 1.0 / floor - (J - floor) / floor ** 2
    return ufl.conditional(ufl.gt(J, floor), 1.0 / ufl.max_value(J, floor),
                           1.0 / floor - (J - floor) / floor ** 2)


def _root_increasing(f, x0):
    """Root of an increasing f: bracket by expanding from x0 (> 0) geometrically."""
    lo, hi = x0, x0
    while f(lo) > 0:
        lo *= 0.5
        if lo < 1e-12:
            raise ValueError("no root: f > 0 down to 1e-12")
    while f(hi) < 0:
        hi *= 2.0
        if hi > 1e12:
            raise ValueError("no root: f < 0 up to 1e12")
    return brentq(f, lo, hi, xtol=1e-15, rtol=1e-14)


def bulk_degradation(g_vol, growth, tension_only=False):
    """The factor on the bulk term: g_vol, or with `tension_only` g_vol only where `growth`
    (J − 1, tr ε or the pressure) is > 0 and 1 elsewhere."""
    return ufl.conditional(ufl.gt(growth, 0.0), g_vol, 1.0) if tension_only else g_vol


@dataclass(frozen=True)
class Material:
    """Base class: compressible material with isochoric-like part 𝒲(I1) and shear modulus μ.

    mu: initial shear modulus, MPa; nu: Poisson's ratio of the linearisation, in (−1, 0.5).
    """

    mu: float = 1.0
    nu: float = 0.45

    law = "abstract"
    parameters = ()       # the law's own parameters beyond mu and nu (case keys material.<name>)
    positive_J = True     # W is defined only for det F > 0 (the solvers reject inverted states)

    def __post_init__(self):
        if not (self.mu > 0):
            raise InputError("mu", self.mu, "the shear modulus must be > 0 (MPa)")
        if not (-1.0 < self.nu < 0.5):
            raise InputError("nu", self.nu, "Poisson's ratio must lie in the open range (-1, 0.5)")

    @property
    def kappa(self):
        """First Lamé constant κ = 2μν/(1 − 2ν), MPa."""
        return 2.0 * self.mu * self.nu / (1.0 - 2.0 * self.nu)

    @property
    def youngs_modulus(self):
        """E = 2μ(1 + ν) of the linearised law, MPa."""
        return 2.0 * self.mu * (1.0 + self.nu)

    def psi_iso(self, I1):
        """𝒲(I1), MPa. Works on UFL expressions and on floats."""
        raise NotImplementedError

    def dpsi_iso(self, I1):
        """d𝒲/dI1, MPa (floats or UFL)."""
        raise NotImplementedError

    def invariants(self, F, plane_strain=True, hoop=None):
        """(I1, J) of a 2D F with out-of-plane stretch 1 (plane strain) or `hoop` = λ_θ
        (axisymmetry; it replaces plane_strain), or of a 3D F (plane_strain False)."""
        if hoop is not None:
            return ufl.tr(F.T * F) + hoop ** 2, ufl.det(F) * hoop
        I1 = ufl.tr(F.T * F) + (1.0 if plane_strain else 0.0)
        return I1, ufl.det(F)

    def kinematic_parts(self, F, plane_strain=True, hoop=None, ln_floor=None):
        """(shear part 𝒲(I1) − μ ln J, volume change J − 1) with W = shear + (κ/2)(J − 1)²;
        `ln_floor`: see `log_extended`; `hoop`: see `invariants`."""
        I1, J = self.invariants(F, plane_strain, hoop)
        return self.psi_iso(I1) - self.mu * log_extended(J, ln_floor), J - 1.0

    def energy(self, F, p=None, plane_strain=True, degradation=(1.0, 1.0), tension_only=False,
               ln_floor=None, hoop=None):
        """g_iso·(shear part) + g_vol·(κ/2)(volume change)², MPa (`kinematic_parts`; for the
        hyperelastic laws g_iso·[𝒲(I1) − μ ln J] + g_vol·(κ/2)(J − 1)²); `degradation` =
        (g_iso, g_vol), e.g. (z² + η, z² + η_κ). −μ ln J goes with 𝒲 so that degraded
        material stays stress-free at F = I for any (g_iso, g_vol).

        With a pressure p the mixed density g_iso·(shear) + p(J − 1) − p²/(2 g_vol κ) is
        returned, whose stationary point p = g_vol·κ(J − 1) gives the same energy: p is the
        *degraded* pressure. (Degrading p(J − 1) − p²/(2κ) as a whole instead is the same
        continuum energy but a bad discretisation: the continuous P1 pressure of a damaged cell
        is set by its intact neighbours, and at fixed p > μ the cell minimises
        −μ ln J + p(J − 1) at J = μ/p < 1, i.e. it collapses and inverts under tension.)

        `tension_only`: the bulk term is degraded only where the volume grows (p > 0), so that
        broken material keeps its bulk stiffness in compression."""
        shear, v = self.kinematic_parts(F, plane_strain, hoop, ln_floor)
        g_iso, g_vol = degradation
        g_k = bulk_degradation(g_vol, v if p is None else p, tension_only)
        if p is None:
            bulk = g_k * 0.5 * self.kappa * v ** 2
        else:
            bulk = p * v - p ** 2 / (2.0 * g_k * self.kappa)
        return g_iso * shear + bulk

    def degradable_energy(self, F, p=None, plane_strain=True, tension_only=False, ln_floor=None,
                          hoop=None):
        """The part of W (MPa) that the phase field degrades, ∂/∂(z²) of the degraded energy:
        the shear part + (κ/2)(volume change)², the bulk term only where the volume grows if
        `tension_only`. With the (undegraded) mixed pressure p = κ(J − 1) the bulk term is
        p²/(2κ): the smooth pressure field rather than the noisy J − 1 of a nearly
        incompressible u."""
        shear, v = self.kinematic_parts(F, plane_strain, hoop, ln_floor)
        bulk = 0.5 * self.kappa * v ** 2 if p is None else p ** 2 / (2.0 * self.kappa)
        if tension_only:
            bulk = ufl.conditional(ufl.gt(v if p is None else p, 0.0), bulk, 0.0)
        return shear + bulk

    # principal-value forms used by the strength surface (floats or UFL)
    def principal_stretches(self, F):
        """In-plane principal stretches (λ₁ ≥ λ₂) of a 2×2 F: closed-form eigenvalues of C."""
        C = F.T * F
        # + 1e-30: the derivative stays finite where λ₁ = λ₂ (the monolithic Jacobian)
        tr, d = C[0, 0] + C[1, 1], ufl.sqrt((C[0, 0] - C[1, 1]) ** 2 + 4.0 * C[0, 1] ** 2 + 1e-30)
        return ufl.sqrt(0.5 * (tr + d)), ufl.sqrt(ufl.max_value(0.5 * (tr - d), 0.0))

    def principal_stresses(self, stretches, p=None, ln_floor=None):
        """Principal nominal (Biot) stresses s_i = ∂W/∂λ_i, MPa; with the mixed pressure p,
        κ(J − 1) is replaced by p; `ln_floor`: of W with ln J extended below it
        (`log_extended`), as the phase field's energy is. Written with ∂J/∂λ_i = ∏_{j≠i} λ_j, so
        that a flattened broken point (λ₂ → 0) gives finite stresses, not 0/0."""
        l1, l2, l3 = stretches
        I1, J = l1 ** 2 + l2 ** 2 + l3 ** 2, l1 * l2 * l3
        w1 = self.dpsi_iso(I1)
        wJ = -self.mu * dlog_extended(J, ln_floor) + (self.kappa * (J - 1.0) if p is None else p)
        dJ = (l2 * l3, l1 * l3, l1 * l2)     # ∂J/∂λ_i
        return tuple(2.0 * w1 * li + wJ * dJi for li, dJi in zip((l1, l2, l3), dJ))

    def principal_energy(self, stretches):
        """W at principal stretches (floats), MPa."""
        l1, l2, l3 = stretches
        I1, J = l1 ** 2 + l2 ** 2 + l3 ** 2, l1 * l2 * l3
        return self.psi_iso(I1) - self.mu * math.log(J) + 0.5 * self.kappa * (J - 1.0) ** 2

    def uniaxial_state(self, s):
        """Principal stretches (λ, λ_t, λ_t) of uniaxial tension with nominal stress s (MPa),
        s2 = s3 = 0, by 1-D root finding on the actual W."""
        def lateral(l1):
            return _root_increasing(lambda lt: self.principal_stresses((l1, lt, lt))[1], 1.0)

        l1 = _root_increasing(lambda l: self.principal_stresses((l, lateral(l), lateral(l)))[0] - s, 1.0)
        lt = lateral(l1)
        return (l1, lt, lt)

    def hydrostatic_state(self, s):
        """Principal stretches (λ, λ, λ) of hydrostatic tension with nominal stress s (MPa)."""
        lam = _root_increasing(lambda l: self.principal_stresses((l, l, l))[0] - s, 1.0)
        return (lam, lam, lam)

    def describe(self):
        return {"law": self.law, "mu": self.mu, "nu": self.nu, "kappa": self.kappa}


@dataclass(frozen=True)
class NeoHookean(Material):
    """𝒲 = μ/2 (I1 − 3)."""

    law = "neo-hookean"

    def psi_iso(self, I1):
        return 0.5 * self.mu * (I1 - 3.0)

    def dpsi_iso(self, I1):
        return 0.5 * self.mu + 0.0 * I1


@dataclass(frozen=True)
class PowerLawI1(Material):
    """Lopez-Pamies (2010) I1 power law ("Ogden, α" of the paper):
    𝒲 = 3^(1−α)/(2α) μ (I1^α − 3^α); α = 1 is Neo-Hookean, initial shear modulus μ for any α."""

    alpha: float = 1.0
    law = "power-law-i1"
    parameters = ("alpha",)

    def __post_init__(self):
        super().__post_init__()
        if not (self.alpha > 0):
            raise InputError("alpha", self.alpha, "the strain-stiffening exponent must be > 0")

    def psi_iso(self, I1):
        a = self.alpha
        return 3.0 ** (1.0 - a) / (2.0 * a) * self.mu * (I1 ** a - 3.0 ** a)

    def dpsi_iso(self, I1):
        return 0.5 * self.mu * (I1 / 3.0) ** (self.alpha - 1.0)

    def describe(self):
        return {**super().describe(), "alpha": self.alpha}


@dataclass(frozen=True)
class LinearElastic(Material):
    """Small-strain isotropic linear elasticity, for the comparison with the linear analyses of
    Kamarei, Kumar & Lopez-Pamies (2024): W = μ ε:ε + (λ/2)(tr ε)², ε = sym(F − I) (plane
    strain: ε_zz = 0), κ = λ the first Lamé constant, the small-strain limit of the
    hyperelastic laws. Degraded as g_iso·μ ε:ε + g_vol·(λ/2)(tr ε)² (mixed: p tr ε −
    p²/(2 g_vol λ)); the strength surface uses the principal Cauchy stresses 2με_i + λ tr ε."""

    law = "linear"
    positive_J = False    # small strain: any displacement gradient is admissible

    def kinematic_parts(self, F, plane_strain=True, hoop=None, ln_floor=None):
        """(μ ε:ε, tr ε) of ε = sym(F − I) with ε_33 = λ_θ − 1 (axisymmetric) or 0."""
        eps = ufl.sym(F - ufl.Identity(2))
        e3 = 0.0 if hoop is None else hoop - 1.0
        return self.mu * (ufl.inner(eps, eps) + e3 ** 2), ufl.tr(eps) + e3

    def principal_stretches(self, F):
        """1 + the in-plane principal strains of ε = sym(F − I)."""
        e = ufl.sym(F - ufl.Identity(2))
        tr, d = e[0, 0] + e[1, 1], ufl.sqrt((e[0, 0] - e[1, 1]) ** 2 + 4.0 * e[0, 1] ** 2 + 1e-30)
        return 1.0 + 0.5 * (tr + d), 1.0 + 0.5 * (tr - d)

    def principal_stresses(self, stretches, p=None, ln_floor=None):
        e = tuple(li - 1.0 for li in stretches)
        vol = self.kappa * (e[0] + e[1] + e[2]) if p is None else p
        return tuple(2.0 * self.mu * ei + vol for ei in e)

    def uniaxial_state(self, s):
        """1 + principal strains of uniaxial stress s: (s/E, −νs/E, −νs/E)."""
        e = s / self.youngs_modulus
        return (1.0 + e, 1.0 - self.nu * e, 1.0 - self.nu * e)

    def hydrostatic_state(self, s):
        """1 + principal strains of hydrostatic stress s: s/(3K), K = λ + 2μ/3."""
        e = s / (3.0 * self.kappa + 2.0 * self.mu)
        return (1.0 + e,) * 3

    def principal_energy(self, stretches):
        e = tuple(li - 1.0 for li in stretches)
        return self.mu * sum(ei ** 2 for ei in e) + 0.5 * self.kappa * sum(e) ** 2


LAWS = {cls.law: cls for cls in (NeoHookean, PowerLawI1, LinearElastic)}
#: every law parameter beyond mu and nu, over all laws (case keys material.<name>)
LAW_PARAMETERS = tuple(dict.fromkeys(p for cls in LAWS.values() for p in cls.parameters))


def make_material(law="neo-hookean", mu=1.0, nu=0.45, **parameters):
    """Material from its law name and parameters (names as in case files); a parameter is
    required by the laws that have it and refused by the others (None: not given)."""
    if not isinstance(law, str) or law not in LAWS:
        raise InputError("material.law", law, f"one of {', '.join(sorted(LAWS))}")
    cls = LAWS[law]
    for name, value in parameters.items():
        if name not in cls.parameters and value is not None:
            takes = [k for k, c in LAWS.items() if name in c.parameters]
            raise InputError(f"material.{name}", value, f"only the {', '.join(takes)} law takes {name}")
    missing = [p for p in cls.parameters if parameters.get(p) is None]
    if missing:
        raise InputError(f"material.{missing[0]}", None, f"the {law} law needs {missing[0]}"
                         + (" > 0, the strain-stiffening exponent (1 is neo-Hookean)" if missing[0] == "alpha" else ""))
    return cls(mu=mu, nu=nu, **{p: parameters[p] for p in cls.parameters})
