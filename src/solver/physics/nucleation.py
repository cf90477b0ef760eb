"""Nucleation models of the phase field: what drives z away from 1 (docs/theory.md,
"Strength-based nucleation"). Each is a `Nucleation`: its toughness G_c (N/mm), regularisation
length ε and element size h (mm), its δ^ε, its constant term (3/8) δ^ε G_c/ε and its c_e; the
registry `NUCLEATION` names them for case files (`fracture.nucleation`).

The strength-based one is the Drucker–Prager driving force c_e of Kamarei, Kumar &
Lopez-Pamies (2024) at finite strain, in the sign convention of the group's codes:

    (3/4) Div[ε δ^ε G_c ∇z] = 2 z W − c_e − (3/8) δ^ε G_c/ε,
    c_e = β₂ √J₂ + β₁ I₁ + z (1 − √(I₁²)/I₁) W,

with I₁, J₂ the 3D invariants of the z²-degraded principal nominal (Biot) stresses
s_i = z² ∂W/∂λ_i. At z = 1 the homogeneous driving term 2W − c_e − 3δ^εG_c/(8ε) vanishes
exactly in uniaxial tension at σ_ts and in hydrostatic tension at σ_hs (the unit test that fixes
the sign). Everything here works on floats (numpy) and on UFL expressions alike, except the
root finding of W_ts, W_hs, which is done once on floats. Units: MPa, mm, N/mm.
"""

import math
from dataclasses import dataclass

import numpy as np
import ufl

from ..errors import InputError
from . import fracture


@dataclass(frozen=True)
class Strength:
    """Uniaxial tensile σ_ts and hydrostatic σ_hs strengths (MPa); σ_hs may be given through
    the uniaxial compressive strength σ_cs: σ_hs = 2σ_tsσ_cs/(3(σ_cs − σ_ts))."""

    sigma_ts: float
    sigma_hs: float

    @classmethod
    def from_values(cls, sigma_ts, sigma_hs=None, sigma_cs=None):
        if not (isinstance(sigma_ts, (int, float)) and sigma_ts > 0):
            raise InputError("sigma_ts", sigma_ts, "the tensile strength must be > 0 (MPa)")
        if (sigma_hs is None) == (sigma_cs is None):
            raise InputError("sigma_hs", sigma_hs, "give exactly one of sigma_hs and sigma_cs (MPa)")
        if sigma_cs is not None:
            if not sigma_cs > sigma_ts:
                raise InputError("sigma_cs", sigma_cs, f"must exceed sigma_ts = {sigma_ts:g} MPa")
            sigma_hs = 2.0 * sigma_ts * sigma_cs / (3.0 * (sigma_cs - sigma_ts))
        if not 3.0 * sigma_hs > sigma_ts:
            raise InputError("sigma_hs", sigma_hs, f"the Drucker–Prager surface needs 3 sigma_hs > "
                             f"sigma_ts = {sigma_ts:g} MPa")
        return cls(float(sigma_ts), float(sigma_hs))

    @property
    def sigma_cs(self):
        return 3.0 * self.sigma_hs * self.sigma_ts / (3.0 * self.sigma_hs - 2.0 * self.sigma_ts) \
            if 3.0 * self.sigma_hs > 2.0 * self.sigma_ts else math.inf


# ------------------------------------------------------------------ principal stretches, stresses
def nominal_stresses(material, stretches, p=None, ln_floor=None):
    """Principal nominal stresses s_i = ∂W/∂λ_i (MPa) of `material`; floats or UFL. With the
    mixed pressure p, κ(J − 1) is replaced by p; `ln_floor`: see `Material.principal_stresses`."""
    return material.principal_stresses(stretches, p, ln_floor)


def invariants(s):
    """(I₁, J₂) of the principal stresses s = (s1, s2, s3)."""
    s1, s2, s3 = s
    return s1 + s2 + s3, ((s1 - s2) ** 2 + (s2 - s3) ** 2 + (s3 - s1) ** 2) / 6.0


def energy_principal(material, stretches):
    """W of `material` at principal stretches (floats), MPa."""
    return material.principal_energy(stretches)


def uniaxial_state(material, s_target):
    """Stretches (λ, λ_t, λ_t) of uniaxial tension with nominal stress s_target (s2 = s3 = 0)."""
    return material.uniaxial_state(s_target)


def hydrostatic_state(material, s_target):
    """Stretches (λ, λ, λ) of hydrostatic tension with nominal stress s_target."""
    return material.hydrostatic_state(s_target)


# ------------------------------------------------------------------ the driving force
def compression_switch(s):
    """1 − √(I₁²)/I₁ of the stresses s: 2 in compression (I₁ < 0), else 0 (no 0/0)."""
    I1 = s[0] + s[1] + s[2]
    if isinstance(I1, (float, np.floating, int)):
        return 2.0 if I1 < 0 else 0.0
    return ufl.conditional(ufl.lt(I1, 0.0), 2.0, 0.0)


class Nucleation:
    """Base of the nucleation models: G_c (N/mm), ε, h (mm) checked once; δ^ε (here 1) and
    the constant term (3/8) δ^ε G_c/ε (MPa); c_e (here 0). A model overrides `ce` and sets
    `delta` (and so `constant`)."""

    name = "abstract"
    delta = 1.0
    compression_switch = staticmethod(compression_switch)

    def __init__(self, Gc, eps, h):
        for key, value, what in (("Gc", Gc, "the toughness must be > 0 (N/mm)"),
                                 ("eps", eps, "the regularization length must be > 0 (mm)"),
                                 ("h", h, "the element size must be > 0 (mm)")):
            if not (isinstance(value, (int, float)) and value > 0):
                raise InputError(key, value, what)
        self.Gc, self.eps, self.h = float(Gc), float(eps), float(h)

    @property
    def constant(self):
        """(3/8) δ^ε G_c / ε, MPa."""
        return 3.0 * self.delta * self.Gc / (8.0 * self.eps)

    def ce(self, s, z, W, switch=None):
        return 0.0

    def driving(self, s, z, W, switch=None):
        """2zW − c_e − (3/8)δ^εG_c/ε (`fracture.driving_force`): > 0 where an intact point
        (z = 1) wants to break; s the undegraded principal nominal stresses."""
        return fracture.driving_force(z, W, self.ce(s, z, W, switch), self.constant)

    def describe(self):
        return {"model": self.name, "Gc": self.Gc, "eps": self.eps, "h": self.h, "delta": self.delta}


class DruckerPragerNucleation(Nucleation):
    """c_e, δ^ε and the constant term for a material, strengths, G_c (N/mm), ε and h (mm)."""

    name = "drucker-prager"

    def __init__(self, material, strength, Gc, eps, h):
        super().__init__(Gc, eps, h)
        Gc, eps, h = self.Gc, self.eps, self.h
        self.material, self.strength = material, strength
        sts, shs = strength.sigma_ts, strength.sigma_hs
        self.W_ts = float(energy_principal(material, uniaxial_state(material, sts)))
        self.W_hs = float(energy_principal(material, hydrostatic_state(material, shs)))
        c = 1.0 + 3.0 * h / (8.0 * eps)
        self.delta = (c ** -2 * (sts + (1 + 2 * math.sqrt(3)) * shs) / ((8 + 3 * math.sqrt(3)) * shs)
                      * 3.0 * Gc / (16.0 * self.W_ts * eps) + c ** -1 * 2.0 / 5.0)
        dG = self.delta * Gc / eps
        self.beta1 = -dG / (8.0 * shs) + 2.0 * self.W_hs / (3.0 * shs)
        self.beta2 = (-math.sqrt(3) * (3 * shs - sts) * dG / (8 * shs * sts)
                      - 2.0 * self.W_hs / (math.sqrt(3) * shs) + 2.0 * math.sqrt(3) * self.W_ts / sts)
        self._constant = 3.0 * dG / 8.0     # (3/8) δ^ε G_c / ε, MPa

    @property
    def constant(self):
        return self._constant

    @classmethod
    def from_case(cls, material, fracture_case, h):
        f = fracture_case
        return cls(material, Strength.from_values(f["sigma_ts"], sigma_hs=f["sigma_hs"],
                                                  sigma_cs=f["sigma_cs"]), f["Gc"], f["eps"], h)

    def ce(self, s, z, W, switch=None):
        """c_e from the *undegraded* principal nominal stresses s, phase field z and W.
        `switch` replaces the compression switch (e.g. a field lagged by the solver)."""
        I1, J2 = invariants(tuple(z ** 2 * si for si in s))
        switch = self.compression_switch(s) if switch is None else switch
        root = math.sqrt(J2) if isinstance(J2, (float, np.floating, int)) else ufl.sqrt(J2 + 1e-30)
        return self.beta2 * root + self.beta1 * I1 + z * switch * W

    def scattered(self, V0, factors):
        """A copy whose σ_hs is σ_hs·factor cell by cell: δ^ε, β₁, β₂, W_hs and the constant
        term become DG0 Functions on V0 (one value per owned cell of `factors`, ghosts
        updated). Used for the strength scatter of Kamarei et al. (2024)."""
        import copy

        import dolfinx.fem as fem

        out = copy.copy(self)
        factors = np.asarray(factors, dtype=float)
        values = {f: DruckerPragerNucleation(self.material, Strength(self.strength.sigma_ts,
                                                                     self.strength.sigma_hs * f),
                                             self.Gc, self.eps, self.h) for f in np.unique(factors)}
        out.scatter = {"min": float(factors.min(initial=1.0)), "max": float(factors.max(initial=1.0))}
        for name in ("delta", "beta1", "beta2", "W_hs", "_constant"):
            fn = fem.Function(V0, name=name.strip("_"))
            fn.x.array[: len(factors)] = [getattr(values[f], name) for f in factors]
            fn.x.scatter_forward()
            setattr(out, name, fn)
        return out

    def describe(self):
        out = {"model": self.name, "sigma_ts": self.strength.sigma_ts, "sigma_hs": self.strength.sigma_hs,
               "sigma_cs": self.strength.sigma_cs, "Gc": self.Gc, "eps": self.eps, "h": self.h,
               "W_ts": self.W_ts}
        if hasattr(self, "scatter"):     # W_hs, δ^ε, β₁, β₂ vary from cell to cell
            return {**out, "sigma_hs_factor_range": [self.scatter["min"], self.scatter["max"]]}
        return {**out, "W_hs": self.W_hs, "delta": self.delta, "beta1": self.beta1, "beta2": self.beta2}


class ClassicalAT1(Nucleation):
    """The classical AT1 phase field, without a strength surface: c_e = 0 and δ = 1, so that
    (3/4) Div[ε G_c ∇z] = 2 z W − (3/8) G_c/ε. Damage starts wherever W > 3G_c/(16ε), whatever
    the stress state; its discrete crack energy per unit length is G_c (1 + 3h/(8ε)) (Bourdin),
    the reference against which the nucleation term is checked. G_c in N/mm, ε, h in mm."""

    name = "AT1"

    @classmethod
    def from_case(cls, material, fracture_case, h):
        return cls(fracture_case["Gc"], fracture_case["eps"], h)

    @property
    def effective_toughness(self):
        """G_c (1 + 3h/(8ε)), N/mm: the toughness the discretised AT1 crack actually has."""
        return self.Gc * (1.0 + 3.0 * self.h / (8.0 * self.eps))


#: the models a case names in `fracture.nucleation`
NUCLEATION = {"drucker-prager": DruckerPragerNucleation, "none": ClassicalAT1}


def make_nucleation(material, fracture_case, h):
    """The nucleation model a case's `fracture` mapping names, for element size h (mm)."""
    return NUCLEATION[fracture_case["nucleation"]].from_case(material, fracture_case, h)


def patch_factors(points, patch, amplitude, seed):
    """Strength factors uniform in [1 − amplitude, 1 + amplitude], one per square patch of side
    `patch` (mm) containing each point (x, y); reproducible from `seed` and independent of the
    mesh partition (each patch draws from its own seeded generator)."""
    ij = np.floor(np.asarray(points)[:, :2] / patch).astype(np.int64)
    patches, which = np.unique(ij, axis=0, return_inverse=True)
    draws = np.array([np.random.default_rng([int(seed), int(i) + 2 ** 31, int(j) + 2 ** 31])
                      .uniform(1.0 - amplitude, 1.0 + amplitude) for i, j in patches])
    return draws[np.asarray(which).reshape(-1)]
