"""Study expansion, config validation before any job starts, and the smoke workflow."""

import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from solver import study as S
from solver.errors import InputError

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = [sys.executable, "-m", "snakemake"]
FID = {"h_tip": 0.005, "num": 4}


def test_grid_expands_to_cases_with_readable_paths_and_shared_meshes():
    study = {"base": {"geometry": {"crack": "cross"}}, "grid": {"material.nu": [0.25, 0.4995],
                                                                "geometry.H": [0.5, 1.0]}}
    cases = S.expand(study, FID)
    assert len(cases) == 4
    paths = {S.case_path(c) for c in cases}
    assert len(paths) == 4
    assert any("nu=0.4995" in p and "H=0.5" in p for p in paths)
    assert len({S.mesh_path(c) for c in cases}) == 2     # ν does not change the mesh
    assert all(c["geometry"]["h_tip"] == 0.005 and c["stretches"]["num"] == 4 for c in cases)


def test_bad_grid_value_names_study_and_key():
    with pytest.raises(InputError, match=r"jcurves.s1: nu"):
        S.expand({"base": {}, "grid": {"material.nu": [0.3, 0.7]}}, FID, "s1")


def snakemake(args, workdir):
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1"}
    return subprocess.run(SNAKEMAKE + ["-s", str(ROOT / "Snakefile"), "--directory", str(workdir)] + args,
                          capture_output=True, text=True, env=env, timeout=900)


@pytest.mark.parametrize("study, needle", [
    ({"fidelty": "quick"}, "fidelty"),                                     # schema: unknown key
    ({"fidelity": "ultra"}, "ultra"),                                      # schema: enum
    ({"jcurves": {"x": {"base": {"geometry": {"a": 0.7}}}}}, "invalid jcurves.x: a"),  # solver ranges
])
def test_bad_config_stops_before_any_job(tmp_path, study, needle):
    cfg = tmp_path / "bad.yaml"
    cfg.write_text(yaml.safe_dump(study))
    res = snakemake(["-j1", "--configfile", str(cfg)], tmp_path)
    assert res.returncode != 0
    assert needle in res.stdout + res.stderr
    assert not (tmp_path / "results").exists()


def test_smoke_workflow_builds_the_figures(tmp_path):
    res = snakemake(["-j2", "--configfile", str(ROOT / "config" / "smoke.yaml")], tmp_path)
    assert res.returncode == 0, res.stderr[-3000:]
    for ext in ("png", "pdf", "csv"):
        assert (tmp_path / "results" / "figures" / f"fig3_jcurves.{ext}").stat().st_size > 1000
    # a second run has nothing to do
    again = snakemake(["-j2", "-n", "--configfile", str(ROOT / "config" / "smoke.yaml")], tmp_path)
    assert again.returncode == 0 and "Nothing to be done" in again.stdout + again.stderr
