"""Damage control follows the unstable step of the Fig. 3(a) layer at ν = 0.25 (quick mesh,
h = ε/3): at λ = 1.33 the horizontal arm runs at fixed load, where the load-controlled passes
take more than 200 passes without converging (one element per pass). Under damage control
each path step converges in a few tens of passes, λ goes down (a snap-back), every step adds
the damage it prescribes, and every path state is a fixed point of the load-controlled passes
at its own λ: the same state that load control would have, had it got there."""

import numpy as np
import pandas as pd
import pytest

from solver.fem import pathfollow
from solver.run.phasefield import run_phasefield

INCREMENT = 0.075        # mm of crack on a symmetry line: ∫(z_n − z) dΩ = 1e-3 mm² per step
STEPS = 3

CASE = {"geometry": {"crack": "cross", "a": 0.1, "D": 10.0, "H": 1.0, "h_tip": 0.0025},
        "material": {"nu": 0.25},
        "fracture": {"Gc": 0.1, "sigma_ts": 1.0, "sigma_hs": 2.0, "eps": 0.02, "h_over_eps": 0.33},
        "stretches": {"stop": 1.4, "num": 40},
        "solver": {"switch": "lagged", "damage_control": INCREMENT, "damage_control_after": 30,
                   "max_path_steps": STEPS},
        "output": {"fields": False, "picture": False}}


@pytest.fixture(scope="module")
def followed(tmp_path_factory):
    """The run, with each path step checked as it is taken: the damage it added, and what
    the load-controlled passes at its λ make of its state (from the step's own start bound)."""
    checks = []
    step = pathfollow.DamageControl.step

    def checked(self, guess=None):
        pf = self.pf
        start_bound = pf.z_step.copy()
        k = step(self, guess)
        added, target = self.damage(), self._last
        force, z = pf.elastic.reaction("top", 1), pf.z.x.array.copy()
        pf.z_step = start_bound          # the bound of the path step, not its result
        passes = pf.solve(pf.current_load)
        checks.append({"added": added, "target": target, "passes": passes,
                       "force": (force, pf.elastic.reaction("top", 1)),
                       "z_change": float(np.abs(pf.z.x.array - z).max())})
        return k

    pathfollow.DamageControl.step = checked
    try:
        out = tmp_path_factory.mktemp("path")
        side = run_phasefield(CASE, out, progress=None)
    finally:
        pathfollow.DamageControl.step = step
    return side, pd.read_csv(out / "history.csv"), checks


def test_the_unstable_step_is_followed_in_converged_path_steps(followed):
    side, hist, _ = followed
    assert side["status"] == "budget", side["reason"]
    assert "3 path steps under damage control (solver.max_path_steps)" in side["reason"]
    since = side["damage_control"]
    assert since["stretch"] == pytest.approx(1.32) and "more than 30 staggered passes" in since["reason"]
    path = hist.iloc[since["row"]:]
    assert len(path) == STEPS
    assert (path.passes <= 30).all(), list(path.passes)       # load control: > 200, unconverged
    # the snap-back: λ and the force fall while the crack grows (measured 1.3159, 1.3125, 1.3108)
    assert np.all(np.diff(np.r_[1.32, path.stretch]) < 0), list(path.stretch)
    assert np.all(np.diff(path.force) < 0) and np.all(np.diff(path.dissipated_energy) > 0)
    assert path.growth_H.iloc[-1] > 0.05 and path.min_z.iloc[-1] < 0.01


def test_every_path_step_adds_its_damage_and_is_a_load_controlled_fixed_point(followed):
    """The damage added is the prescribed one to the root's tolerance (1e-3); the load-
    controlled passes at the path's λ converge in their first pass (max|Δz| < tol_z = 1e-4)
    and keep its force to 1e-5."""
    *_, checks = followed
    assert len(checks) == STEPS
    for c in checks:
        assert c["added"] == pytest.approx(c["target"], rel=pathfollow.DAMAGE_RTOL * 1.01), c
        assert c["passes"] == 1 and c["z_change"] < 1e-4, c
        assert c["force"][1] == pytest.approx(c["force"][0], rel=1e-5), c


def test_a_run_killed_under_damage_control_resumes_under_it(followed, tmp_path):
    """SIGKILL once the first path step is checkpointed, the same command again: the run
    resumes under damage control (not with a load step to the next stretch), counts the path
    steps before the kill against solver.max_path_steps, and ends with the rows of the
    uninterrupted run (to the staggered tolerance), taking the same passes in every step. The
    checkpoint of that path step holds what the next one depends on: the predictor's other
    point (the state the switch went on from) and the increments."""
    import json

    from helpers import kill_and_rerun

    side, hist, _ = followed
    first_path_step = tmp_path / ".killed.checkpoint" / f"step-{side['damage_control']['row'] + 1:06d}"
    saved = {}

    def after_kill():
        saved.update(json.loads((first_path_step / "state.json").read_text())["meta"]["path_control"])
        saved["arrays"] = sorted(np.load(next(first_path_step.glob("*.npz"))).files)
        return not (tmp_path / "killed").exists()

    res = kill_and_rerun(CASE, tmp_path, first_path_step.exists, within=300, after_kill=after_kill)
    assert res.returncode == 1 and "solver: case budget: 3 path steps" in res.stderr, res.stderr[-2000:]
    resumed = json.loads((tmp_path / "killed" / "phasefield.json").read_text())
    assert resumed["resumed_from"] is not None and resumed["resumed_from"] < 1.32
    assert resumed["status"] == "budget" and resumed["damage_control"] == side["damage_control"]
    again = pd.read_csv(tmp_path / "killed" / "history.csv")
    assert list(again.stretch) == pytest.approx(list(hist.stretch), abs=1e-5)
    assert again.force.values == pytest.approx(hist.force.values, rel=1e-4)
    assert list(again.passes) == list(hist.passes) and list(again.cutbacks) == list(hist.cutbacks)
    increment = INCREMENT * 2.0 * CASE["fracture"]["eps"] / 3.0
    assert saved["t"] == pytest.approx(0.32) and saved["last"] == saved["next"] == pytest.approx(increment)
    assert {"path_w", "path_z"} <= set(saved["arrays"]), saved


@pytest.mark.mpi
def test_damage_control_on_two_ranks_follows_the_serial_path(followed, tmp_path):
    """The same case under mpirun -n 2, two path steps: t is one Anderson entry held by rank
    0, the damage and the root are reduced over the ranks; the rows are the serial run's (to
    the staggered tolerance; measured: λ within 3e-6)."""
    import os
    import subprocess
    import sys

    import yaml

    from helpers import MPI_ENV

    side, hist, _ = followed
    cfg = tmp_path / "case.yaml"
    cfg.write_text(yaml.safe_dump({**CASE, "solver": {**CASE["solver"], "max_path_steps": 2}}))
    res = subprocess.run(["mpirun", "-n", "2", sys.executable, "-m", "solver", "phasefield", "--config", str(cfg),
                          "--quiet", "--out", str(tmp_path / "out")], capture_output=True, text=True,
                         env={**os.environ, **MPI_ENV, "OPENBLAS_NUM_THREADS": "1"}, timeout=900)
    assert "solver: case budget: 2 path steps" in res.stderr, res.stderr[-2000:]
    two = pd.read_csv(tmp_path / "out" / "history.csv")
    n = side["damage_control"]["row"] + 2
    assert len(two) == n
    assert list(two.stretch) == pytest.approx(list(hist.stretch[:n]), abs=1e-5)
    assert two.force.values == pytest.approx(hist.force.values[:n], rel=1e-4)
