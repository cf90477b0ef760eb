"""A phase-field pre-crack starts to run when its energy release rate reaches the toughness
(physics.md §6, item 6): the dead-loaded centre-cracked strip of `helpers.griffith_onset`
(ε/a = 0.05, h = ε/5), G from Tada's formula (checked against the J-integral of the cut to
0.07 % in test_jintegral). The crack carries its AT1 damage profile ("profiled"): a clean cut
must first build the tip damage zone, which costs a barrier that does not vanish with ε
(benchmarks/griffith_onset.py: 1.46–1.47 G_c for classical AT1, 1.05–1.06 G_c with nucleation).
Onset is bracketed to one step of 0.01 G_c."""

import numpy as np
import pytest

from helpers import griffith_onset

STEPS = [0.5, 0.8] + list(np.round(np.arange(0.9, 1.2, 0.01), 4))


def test_classical_at1_crack_runs_at_its_discrete_toughness(tmp_path):
    """Classical AT1 (no strength surface): onset within 5 % of G_c (1 + 3h/(8ε)) = 1.075 G_c
    (measured between 1.03 and 1.04 G_c): the phase-field machinery (dissipation, bounds,
    staggered solver) reproduces Griffith."""
    last, ran, tough = griffith_onset(tmp_path, 0.05, STEPS, model="none", precrack="profiled")
    assert tough == pytest.approx(1.075e-3)
    assert last is not None and ran is not None
    assert 0.95 * tough <= last * 1e-3 and ran * 1e-3 <= 1.05 * tough


def test_strength_based_crack_runs_at_Gc(tmp_path):
    """Drucker–Prager nucleation with δ^ε of physics.md (material length 5ε): onset within
    5 % of G_c (measured between 0.95 and 0.96 G_c). At ε/a = 0.025 it is 1.09–1.10 G_c
    (benchmark): the explicit δ^ε formula then overestimates the toughness by ~10 %."""
    last, ran, tough = griffith_onset(tmp_path, 0.05, STEPS, model="drucker-prager", precrack="profiled")
    assert tough == 1e-3
    assert last is not None and ran is not None
    assert 0.95 <= last + 1e-9 and ran <= 1.05
