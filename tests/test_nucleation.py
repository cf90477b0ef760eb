"""The Drucker–Prager driving force (docs/theory.md, "Strength-based nucleation"): exact points, signs, strength input."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from solver.errors import InputError
from solver.physics.materials import LinearElastic, NeoHookean, PowerLawI1
from solver.physics.nucleation import DruckerPragerNucleation, Strength, energy_principal, hydrostatic_state, nominal_stresses, uniaxial_state

MATS = [NeoHookean(mu=1.0, nu=0.4995), NeoHookean(mu=0.52, nu=0.49), PowerLawI1(mu=0.59, nu=0.45, alpha=4.0)]


def driving_at(model, state):
    s = nominal_stresses(model.material, state)
    return model.driving(s, 1.0, float(energy_principal(model.material, state)))


@pytest.mark.parametrize("mat", MATS, ids=["nh-0.4995", "nh-0.49", "pl-a4"])
@pytest.mark.parametrize("eps, h", [(0.02, 0.004), (0.1, 0.005), (0.01, 0.01)])
def test_exact_points_and_signs(mat, eps, h):
    """2W − c_e − 3δG_c/(8ε) = 0 to round-off at σ_ts uniaxial and σ_hs hydrostatic, for any
    ε and h; negative 5 % below, positive 5 % above."""
    st = Strength.from_values(sigma_ts=0.3, sigma_hs=0.9)
    model = DruckerPragerNucleation(mat, st, Gc=0.05, eps=eps, h=h)
    for state_of, sigma in ((uniaxial_state, st.sigma_ts), (hydrostatic_state, st.sigma_hs)):
        exact = state_of(mat, sigma)
        assert nominal_stresses(mat, exact)[0] == pytest.approx(sigma, rel=1e-12)
        scale = model.constant
        assert abs(driving_at(model, exact)) < 1e-9 * scale
        assert driving_at(model, state_of(mat, 0.95 * sigma)) < 0
        assert driving_at(model, state_of(mat, 1.05 * sigma)) > 0


def test_uniaxial_state_is_uniaxial():
    mat = NeoHookean(mu=1.0, nu=0.3)
    l1, l2, l3 = uniaxial_state(mat, 0.5)
    s = nominal_stresses(mat, (l1, l2, l3))
    assert s[1] == pytest.approx(0.0, abs=1e-12) and s[2] == pytest.approx(0.0, abs=1e-12)
    assert l1 > 1.0 > l2


@pytest.mark.parametrize("mat", MATS, ids=["nh-0.4995", "nh-0.49", "pl-a4"])
def test_stresses_of_the_extended_energy_are_its_derivatives_and_stay_finite_when_flattened(mat):
    """With ln J extended below J₀ (the phase field's energy), s_i = ∂W/∂λ_i (central
    differences, 1e-6 relative) at a regular state and at states flattened past J₀ (λ₂ = 1e-3
    and 0, a broken point that u has flattened): there the stresses stay finite, where −μ/J
    made them infinite. Above J₀ they are the plain law's to round-off."""
    floor = 1e-2

    def energy(st):   # W with the extension of log_extended, written out here
        l1, l2, l3 = st
        J = l1 * l2 * l3
        ln = math.log(J) if J > floor else math.log(floor) + (J - floor) / floor - (J - floor) ** 2 / (2 * floor ** 2)
        return float(mat.psi_iso(l1 ** 2 + l2 ** 2 + l3 ** 2)) - mat.mu * ln + 0.5 * mat.kappa * (J - 1.0) ** 2

    for state in ((1.2, 0.9, 1.0), (1.3, 1e-3, 1.0), (1.3, 0.0, 1.05)):
        s = nominal_stresses(mat, state, ln_floor=floor)
        assert all(math.isfinite(si) for si in s)
        for i in range(3):
            d = 1e-6 * max(state[i], 1.0)
            up, down = list(state), list(state)
            up[i] += d
            down[i] -= d
            fd = (energy(up) - energy(down)) / (2 * d)
            assert s[i] == pytest.approx(fd, rel=1e-6, abs=1e-6 * mat.kappa)
    regular = (1.2, 0.9, 1.0)
    assert nominal_stresses(mat, regular, ln_floor=floor) == pytest.approx(nominal_stresses(mat, regular), rel=1e-14)
    with pytest.raises(ZeroDivisionError):
        nominal_stresses(mat, (1.3, 0.0, 1.05))     # the plain law at a flattened point


def test_compression_does_not_nucleate():
    """Hydrostatic compression: the z(1 − sgn I1)W term cancels 2zW, the driving stays < 0."""
    mat = NeoHookean(mu=1.0, nu=0.45)
    model = DruckerPragerNucleation(mat, Strength.from_values(0.3, sigma_hs=0.9), 0.05, 0.02, 0.004)
    for lam in (0.9, 0.7, 0.5):
        assert driving_at(model, (lam, lam, lam)) < 0


def test_sigma_cs_input_and_small_strain_limit():
    """σ_hs from σ_cs; the silicone of Kamarei et al. (σ_ts = 0.24, σ_cs = 0.3086 MPa) gives
    σ_hs ≈ 0.72 MPa = 3σ_ts; with a stiff small-strain material W_ts → σ_ts²/(2E)."""
    st = Strength.from_values(0.24, sigma_cs=0.3086)
    assert st.sigma_hs == pytest.approx(0.72, rel=2e-3)
    assert st.sigma_cs == pytest.approx(0.3086, rel=1e-12)
    mat = NeoHookean(mu=1000.0, nu=0.3)
    model = DruckerPragerNucleation(mat, st, 0.075, 0.02, 0.004)
    assert model.W_ts == pytest.approx(0.24 ** 2 / (2 * mat.youngs_modulus), rel=1e-3)


@pytest.mark.parametrize("kwargs, key", [({"sigma_ts": 0.3, "sigma_hs": 0.09}, "sigma_hs"),
                                         ({"sigma_ts": 0.3}, "sigma_hs"),
                                         ({"sigma_ts": 0.3, "sigma_cs": 0.2}, "sigma_cs"),
                                         ({"sigma_ts": -1.0, "sigma_hs": 1.0}, "sigma_ts")])
def test_bad_strengths(kwargs, key):
    with pytest.raises(InputError, match=key):
        Strength.from_values(**kwargs)


def test_linear_elastic_strength_energies_are_the_textbook_ones():
    """Small-strain law: W_ts = σ_ts²/(2E), W_hs = σ_hs²/(2K) with K = λ + 2μ/3 (1e-10
    relative), and the exact strength points hold as for the hyperelastic laws."""
    mat = LinearElastic(mu=0.15142 / (2 * 1.4995), nu=0.4995)      # Kamarei et al. silicone
    st = Strength.from_values(0.24, sigma_cs=0.3086)
    model = DruckerPragerNucleation(mat, st, Gc=0.075, eps=0.02, h=0.004)
    K = mat.kappa + 2.0 * mat.mu / 3.0
    assert model.W_ts == pytest.approx(st.sigma_ts ** 2 / (2 * mat.youngs_modulus), rel=1e-10)
    assert model.W_hs == pytest.approx(st.sigma_hs ** 2 / (2 * K), rel=1e-10)
    for state_of, sigma in ((uniaxial_state, st.sigma_ts), (hydrostatic_state, st.sigma_hs)):
        assert abs(driving_at(model, state_of(mat, sigma))) < 1e-9 * model.constant
        assert driving_at(model, state_of(mat, 1.05 * sigma)) > 0


def test_strength_scatter_patches_and_fields():
    """±10 % patches: reproducible from the seed, constant within a patch, inside the range;
    the scattered DG0 constants are those of the strength σ_hs·factor, cell by cell (1e-12)."""
    from helpers import rectangle_domain
    from solver.fem import compat as C
    from solver.physics.nucleation import patch_factors

    pts = np.array([[0.01, 0.01], [0.09, 0.05], [0.15, 0.01], [1.23, 0.31]])
    f = patch_factors(pts, 0.1, 0.1, seed=7)
    assert np.array_equal(f, patch_factors(pts, 0.1, 0.1, seed=7))
    assert f[0] == f[1] and f[0] != f[2]                  # same patch, neighbouring patch
    assert not np.array_equal(f, patch_factors(pts, 0.1, 0.1, seed=8))
    many = patch_factors(np.random.default_rng(0).uniform(0, 5, (2000, 2)), 0.1, 0.1, seed=1)
    assert many.min() >= 0.9 and many.max() <= 1.1 and many.max() - many.min() > 0.15

    mat = LinearElastic(mu=0.05, nu=0.4995)
    base = DruckerPragerNucleation(mat, Strength.from_values(0.24, sigma_cs=0.3086), 0.075, 0.02, 0.004)
    dom = rectangle_domain(L=0.3, H=0.2, nx=3, ny=2)
    V0 = C.functionspace(dom.mesh, "DG", 0)
    n0 = V0.dofmap.index_map.size_local
    fac = patch_factors(V0.tabulate_dof_coordinates()[:n0], 0.1, 0.1, seed=3)
    sc = base.scattered(V0, fac)
    for c in range(n0):
        ref = DruckerPragerNucleation(mat, Strength(0.24, base.strength.sigma_hs * fac[c]), 0.075, 0.02, 0.004)
        for name in ("delta", "beta1", "beta2", "W_hs", "constant"):
            assert getattr(sc, name).x.array[c] == pytest.approx(getattr(ref, name), rel=1e-12)


def test_classical_at1_has_no_strength_surface():
    """ClassicalAT1: damage starts where W = 3G_c/(16ε) in any stress state (uniaxial and
    hydrostatic alike), δ = 1, discrete toughness G_c (1 + 3h/(8ε)); bad values are named."""
    from solver.physics.nucleation import ClassicalAT1

    mat = NeoHookean(mu=1.0, nu=0.45)
    model = ClassicalAT1(Gc=0.05, eps=0.02, h=0.004)
    assert model.delta == 1.0
    assert model.effective_toughness == pytest.approx(0.05 * (1 + 3 * 0.004 / (8 * 0.02)), rel=1e-14)
    threshold = 3 * 0.05 / (16 * 0.02)
    for state_of in (uniaxial_state, hydrostatic_state):
        sigma = brentq(lambda s: float(energy_principal(mat, state_of(mat, s))) - threshold, 1e-3, 10.0)
        def drive(stress):
            st = state_of(mat, stress)
            return model.driving(nominal_stresses(mat, st), 1.0, float(energy_principal(mat, st)))
        assert abs(drive(sigma)) < 1e-12
        assert drive(0.95 * sigma) < 0 < drive(1.05 * sigma)
    with pytest.raises(InputError, match="eps"):
        ClassicalAT1(Gc=0.05, eps=0.0, h=0.004)
