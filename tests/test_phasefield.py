"""Phase field with nucleation: a homogeneous bar nucleates where the strength surface says,
irreversibility holds, and bad input is named."""

import numpy as np
import pytest
from scipy.optimize import brentq

from helpers import rectangle_domain
from solver.elasticity import Dirichlet
from solver.errors import InputError
from solver.materials import NeoHookean
from solver.nucleation import DruckerPragerNucleation, Strength, energy_principal, nominal_stresses
from solver.phasefield import PhaseFieldSolver

MAT = NeoHookean(mu=1.0, nu=0.45)
NUC = DruckerPragerNucleation(MAT, Strength.from_values(0.5, sigma_hs=1.5), Gc=0.05, eps=0.05, h=0.02)
BAR_BCS = [Dirichlet("left", 0), Dirichlet("bottom", 1), Dirichlet("top", 1, per_load=0.2)]


def plane_strain_onset():
    """λ at which the homogeneous plane-strain uniaxial state (s_xx = 0, λ_z = 1) reaches the
    strength surface: 2W − c_e − 3δG_c/(8ε) = 0 at z = 1."""
    def state(lam):
        return (brentq(lambda l1: nominal_stresses(MAT, (l1, lam, 1.0))[0], 0.2, 2.0), lam, 1.0)

    def drive(lam):
        st = state(lam)
        return NUC.driving(nominal_stresses(MAT, st), 1.0, float(energy_principal(MAT, st)))
    return brentq(drive, 1.0001, 3.0)


@pytest.fixture(scope="module")
def bar():
    pf = PhaseFieldSolver(rectangle_domain(L=1.0, H=0.2, nx=50, ny=10), MAT, NUC, BAR_BCS)
    yield pf, plane_strain_onset()
    pf.destroy()


def test_homogeneous_bar_nucleates_at_the_strength_surface(bar):
    """z stays 1 up to 0.995 λ_c and has dropped by 1.01 λ_c (λ_c from the strength surface)."""
    pf, lam_c = bar
    pf.ramp([0.5 * (lam_c - 1), 0.995 * lam_c - 1.0])
    assert pf.min_z() == pytest.approx(1.0, abs=1e-8)
    pf.ramp([1.01 * lam_c - 1.0], max_step=0.002)
    assert pf.min_z() < 0.99


def test_irreversibility_on_unloading(bar):
    """Strict irreversibility: unloading after damage never lets z grow back."""
    pf, lam_c = bar
    pf.ramp([1.05 * lam_c - 1.0], max_step=0.005)
    z_loaded = pf.z.x.array.copy()
    assert z_loaded.min() < 0.9
    pf.ramp([0.5 * (lam_c - 1.0)], max_step=0.02)
    assert np.all(pf.z.x.array <= z_loaded + 1e-12)
    e = pf.energies()
    assert e["dissipated"] > 0 and e["elastic"] > 0


@pytest.mark.parametrize("kwargs, key", [({"eta": 0.0}, "eta"), ({"irreversibility": "soft"}, "irreversibility")])
def test_bad_phase_field_input(kwargs, key):
    with pytest.raises(InputError, match=key):
        PhaseFieldSolver(rectangle_domain(nx=2, ny=2), MAT, NUC, BAR_BCS, **kwargs)
