"""A user's files are never lost and bad input never becomes a result, checked without a
solve: the output-folder rules, refused inputs (one message naming the key, exit 2, nothing
written), atomic checkpoints, the workflow's integrity check and the commands' help. The
commands run in-process (`solver.cli.main`); data-loss tests run in a scratch folder and check
that a sentinel survives."""

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from cli_helpers import TINY, cli, intact, one_message
from solver.cases import study as S
from solver.cli import main
from solver.errors import InputError
from solver.io.checkpoint import Checkpoint
from solver.io.integrity import find_corrupt
from solver.io.output import atomic_directory


@pytest.mark.parametrize("command", ["jcurve", "phasefield"])
@pytest.mark.parametrize("out", [".", "", "./", "..", "sub/.."])
def test_out_naming_the_current_folder_or_nothing_is_refused(scratch, capsys, command, out):
    rc, err = cli([command, *TINY, "--out", out], capsys)
    assert rc == 2
    one_message(err, "--out")
    intact(scratch)
    assert sorted(p.name for p in scratch.iterdir()) == ["sentinel", "sub"]


@pytest.mark.parametrize("command", ["jcurve", "phasefield"])
def test_out_naming_a_foreign_folder_is_refused_and_left_alone(scratch, capsys, command):
    rc, err = cli([command, *TINY, "--out", "sub"], capsys)
    assert rc == 2 and "not a result of this program" in one_message(err, "--out")
    intact(scratch)
    assert sorted(p.name for p in scratch.iterdir()) == ["sentinel", "sub"]   # no checkpoint, no scratch


def test_bad_output_paths_are_refused_before_any_work(scratch, capsys):
    for out, why in (("sentinel", "is an existing file"), ("sentinel/run", "is a file, so no folder")):
        rc, err = cli(["jcurve", *TINY, "--out", out], capsys)
        assert rc == 2 and why in one_message(err, "--out")
    intact(scratch)


def test_an_unwritable_folder_is_refused():
    """As an unprivileged user (root writes everywhere, so the check runs as `nobody`), in a
    folder that user may enter but not write."""
    import tempfile
    tmp_path = Path(tempfile.mkdtemp(prefix="solver-ro-", dir="/tmp"))
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    tmp_path.chmod(0o755)
    code = ("import sys; from solver.io.output import check_out_dir; from solver.errors import InputError\n"
            "try: check_out_dir(sys.argv[1])\nexcept InputError as e: print(e); sys.exit(2)")
    cmd = [sys.executable, "-c", code, str(ro / "run")]
    if os.geteuid() == 0:
        if not shutil.which("setpriv"):
            pytest.skip("running as root without setpriv: cannot become an unprivileged user")
        cmd = ["setpriv", "--reuid=65534", "--regid=65534", "--clear-groups", *cmd]
    res = subprocess.run(cmd, capture_output=True, text=True, cwd="/", env={**os.environ, "HOME": "/tmp"})
    try:
        assert res.returncode == 2, res.stderr
        assert "invalid --out" in res.stdout and "is not writable" in res.stdout
        assert list(ro.iterdir()) == []
    finally:
        ro.chmod(0o755)
        shutil.rmtree(tmp_path)


@pytest.mark.parametrize("command, args, key", [
    ("jcurve", ["--set", "stretches.values=[1.01,.nan]"], "stretches.values"),
    ("jcurve", ["--set", "stretches.values=[1.01,.inf]"], "stretches.values"),
    ("phasefield", ["--set", "stretches.values=[1.01,.nan]"], "stretches.values"),
    ("jcurve", ["--set", "stretches.stop=.inf"], "stretches.stop"),
    ("jcurve", ["--set", "material.nu=[1,"], "--set material.nu"),
    ("jcurve", ["--set", "material.nu=\t0.3: x"], "--set material.nu"),
    ("jcurve", ["--set", "=3"], "--set"),
    ("jcurve", ["--set", "material..nu=0.3"], "--set"),
    ("jcurve", ["--set", "solver.max_cutbacks=-1"], "solver.max_cutbacks"),
    ("jcurve", ["--set", "solver.tip_mesh_retries=6"], "solver.tip_mesh_retries"),
    ("jcurve", ["--set", "solver.tip_mesh_retries=1.5"], "solver.tip_mesh_retries"),
    ("jcurve", ["--set", "solver.max_iterations=-3"], "solver.max_iterations"),
    ("jcurve", ["--set", "solver.max_iterations=0"], "solver.max_iterations"),
    ("jcurve", ["--set", "geometry.D=1.0e+308"], "geometry.D"),
    ("jcurve", ["--set", "material.mu=1.0e+308"], "material.mu"),
    ("jcurve", ["--set", "stretches.stop=1.0e+308"], "stretches.stop"),
    ("jcurve", ["--set", "geometry.h_tip=1e-7"], "geometry.h_tip"),
    ("jcurve", ["--set", "geometry.h_tip=1e308"], "geometry.h_tip"),
    ("jcurve", ["--set", "geometry.r_tip=0.3", "--set", "geometry.h_tip=0.0001"], "geometry.h_tip"),
    ("jcurve", ["--set", "material.law=power-law-i1"], "material.alpha"),
    ("jcurve", ["--set", "material.law=[1]"], "material.law"),
    ("jcurve", ["--set", "material=1", "--set", "material.nu=0.3"], "--set material"),
    ("phasefield", ["--set", "fracture.h_over_eps=0.34"], "fracture.h_over_eps"),
    ("phasefield", ["--set", "fracture.sigma_ts=.inf"], "fracture.sigma_ts"),
    ("mesh", ["--set", "geometry.D=1e4", "--set", "geometry.h_max=0.001"], "geometry.h_max"),
])
def test_bad_input_gets_one_message_naming_the_key(scratch, capsys, command, args, key):
    out = "out.msh" if command == "mesh" else "out"
    rc, err = cli([command, *args, "--out", out], capsys)
    assert rc == 2
    one_message(err, key)
    intact(scratch)
    assert sorted(p.name for p in scratch.iterdir()) == ["sentinel", "sub"]


def test_cell_estimate_names_the_mesh_size_and_why(capsys, tmp_path):
    rc, err = cli(["jcurve", "--set", "geometry.h_tip=0.0001", "--set", "geometry.r_tip=0.3",
                   "--out", str(tmp_path / "o")], capsys)
    assert rc == 2 and re.search(r"the mesh would have about [0-9.e+]+ triangles", err)


@pytest.mark.parametrize("text, why", [
    ("geometry: {D: [1,\n", "not valid YAML"),
    ("geometry:\n\tD: 10\n", "not valid YAML"),
    ("- 1\n- 2\n", "must hold a mapping"),
])
def test_malformed_case_files_are_named(tmp_path, capsys, text, why):
    case = tmp_path / "case.yaml"
    case.write_text(text)
    rc, err = cli(["jcurve", "--config", str(case), "--out", str(tmp_path / "o")], capsys)
    assert rc == 2 and why in one_message(err, "--config")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["case.yaml"]


@pytest.mark.parametrize("config, why", [("DIR", "is a folder"), ("missing.yaml", "no such file")])
def test_config_that_is_no_file_is_named(tmp_path, capsys, config, why):
    path = tmp_path if config == "DIR" else tmp_path / config
    rc, err = cli(["phasefield", "--config", str(path), "--out", str(tmp_path / "o")], capsys)
    assert rc == 2 and why in one_message(err, "--config")


def test_numbers_in_every_usual_notation_are_numbers(capsys, tmp_path):
    rc = main(["jcurve", "--set", "geometry.h_tip=1e-3", "--set", "solver.rtol=1E-8",
               "--set", "stretches.stop=12e-1", "--check", "--out", str(tmp_path / "o")])
    cfg = yaml.safe_load(capsys.readouterr().out)
    assert rc == 0 and cfg["geometry"]["h_tip"] == 1e-3 and cfg["solver"]["rtol"] == 1e-8
    assert cfg["stretches"]["stop"] == pytest.approx(1.2)
    case = tmp_path / "case.yaml"
    case.write_text("geometry: {h_tip: 5e-3}\nsolver: {atol: 1e-9}\n")
    assert main(["jcurve", "--config", str(case), "--check", "--out", str(tmp_path / "o")]) == 0
    cfg = yaml.safe_load(capsys.readouterr().out)
    assert cfg["geometry"]["h_tip"] == 5e-3 and cfg["solver"]["atol"] == 1e-9
    # and in a workflow config (Snakemake's reader is YAML 1.1): the study sees numbers
    from solver.cases.yamlio import numbers_in
    assert numbers_in({"a": ["1e-3", "x", {"b": "2E3"}]}) == {"a": [1e-3, "x", {"b": 2000.0}]}


def test_phase_field_resolution_bound_is_the_one_the_message_states(capsys, tmp_path):
    ok = main(["phasefield", "--set", "fracture.h_over_eps=0.3333333333", "--check", "--out", str(tmp_path / "o")])
    capsys.readouterr()
    rc, err = cli(["phasefield", "--set", "fracture.h_over_eps=0.34", "--out", str(tmp_path / "o")], capsys)
    assert ok == 0 and rc == 2 and "h_over_eps <= 0.333333" in err


def test_a_workflow_study_with_a_nan_stretch_is_refused():
    study = {"base": {"stretches": {"values": [1.01, float("nan")]}}}
    with pytest.raises(InputError, match=r"jcurves.s: stretches.values"):
        S.expand(study, {"h_tip": 0.005, "num": 4}, "s", kind="jcurves")
    with pytest.raises(InputError, match=r"phasefield.s: stretches.values"):
        S.expand(study, {"h_over_eps": 0.3, "pf_num": 4}, "s", kind="phasefield")


def test_checkpoint_is_one_unit_a_kill_leaves_the_previous_step(tmp_path, monkeypatch):
    out = tmp_path / "run"
    ck = Checkpoint(out, {"case": 1})
    ck.save([{"stretch": 1.01}], 0.01, z=np.full(3, 0.9))
    # killed while writing step 2: its arrays are written, its rows are not
    real = Path.rename
    monkeypatch.setattr(Path, "rename", lambda self, target: (_ for _ in ()).throw(KeyboardInterrupt()))
    with pytest.raises(KeyboardInterrupt):
        ck.save([{"stretch": 1.01}, {"stretch": 1.02}], 0.02, z=np.full(3, 0.5))
    monkeypatch.setattr(Path, "rename", real)
    rows, load, parts = Checkpoint(out, {"case": 1}).load()
    assert rows == [{"stretch": 1.01}] and load == 0.01 and np.all(parts[0]["z"] == 0.9)
    again = Checkpoint(out, {"case": 1})      # the next save clears the partial step
    again.save([{"stretch": 1.01}, {"stretch": 1.02}], 0.02, z=np.full(3, 0.5))
    assert [p.name for p in again.dir.iterdir()] == ["step-000003"]      # one complete step, no partial
    assert Checkpoint(out, {"case": 2}).load() is None          # other parameters: not resumed
    (again.dir / "mine.txt").write_text("x")
    again.remove()                                             # removes only its own files
    assert sorted(p.name for p in again.dir.iterdir()) == ["mine.txt"]
    with pytest.raises(InputError, match="is not a checkpoint of this program"):
        Checkpoint(out, {"case": 1})


def test_kept_states_live_while_a_saved_step_names_them(tmp_path, monkeypatch):
    """A kept state is written as one unit, read back by a resumed run while the last saved
    step names it in `keep`, and removed once a newer complete step no longer does (or the
    steps are discarded); a kill while writing one leaves nothing that loads."""
    ck = Checkpoint(tmp_path / "run", {"case": 1})
    ck.save_kept(2, z=np.full(3, 0.8))
    ck.save([{"stretch": 1.01}], 0.01, keep=[2], z=np.full(3, 0.7))
    assert np.all(Checkpoint(tmp_path / "run", {"case": 1}).load_kept(2)[0]["z"] == 0.8)
    real = Path.rename
    monkeypatch.setattr(Path, "rename", lambda self, target: (_ for _ in ()).throw(KeyboardInterrupt()))
    with pytest.raises(KeyboardInterrupt):
        ck.save_kept(5, z=np.full(3, 0.6))
    monkeypatch.setattr(Path, "rename", real)
    assert ck.load_kept(5) is None
    ck.save([{"stretch": 1.01}, {"stretch": 1.02}], 0.02, keep=[2], z=np.full(3, 0.5))
    assert sorted(p.name for p in ck.dir.iterdir()) == ["kept-000002", "step-000002"]
    ck.save_kept(5, z=np.full(3, 0.6))
    ck.save([{"stretch": 1.01}] * 3, 0.03, keep=[5], z=np.full(3, 0.4))
    assert sorted(p.name for p in ck.dir.iterdir()) == ["kept-000005", "step-000003"]
    ck.discard_steps()
    assert list(ck.dir.iterdir()) == []


def test_saved_arrays_are_taken_up_by_their_dof_keys_on_another_partition():
    """Two ranks saved their dofs (owned and ghost, so one dof twice); a rank of another
    partition takes the values of its own dofs, in its own order, by their keys; a dof that no
    part holds is named."""
    from solver.fem.dofkeys import localize

    parts = [{"keys_z": np.array([7, 3, 5]), "z": np.array([0.7, 0.3, 0.5])},
             {"keys_z": np.array([5, 11, 2]), "z": np.array([0.5, 1.1, 0.2])}]
    mine = np.array([2, 5, 11, 7])
    assert localize(parts, "keys_z", "z", mine) == pytest.approx([0.2, 0.5, 1.1, 0.7], abs=0)
    with pytest.raises(KeyError, match="dof key 4 of z is in no saved part"):
        localize(parts, "keys_z", "z", np.array([2, 4]))


def test_only_complete_results_that_mismatch_are_reported_and_none_is_removed(tmp_path):
    running = tmp_path / "running"          # a job still writing: no SHA256SUMS yet
    running.mkdir()
    (running / "jcurve.csv").write_text("stretch\n1.0\n")
    good, bad = tmp_path / "good", tmp_path / "bad"
    for d in (good, bad):
        with atomic_directory(d) as work:
            (work / "t.csv").write_text("a\n1\n")
    (bad / "t.csv").write_text("a\n2\n")
    assert find_corrupt([running, good, bad, tmp_path / "absent"]) == [(str(bad), f"{bad}/t.csv does "
                                                                       "not match its checksum")]
    assert running.exists() and bad.exists()


@pytest.mark.parametrize("command, needle", [("jcurve", "J-integral"), ("phasefield", "phase-field"),
                                             ("mesh", "gmsh")])
def test_help_says_what_the_command_computes_its_keys_and_an_example(capsys, command, needle):
    with pytest.raises(SystemExit) as ex:
        main([command, "--help"])
    text = capsys.readouterr().out
    assert ex.value.code == 0 and needle in text
    assert "main case keys (default):" in text and "example:" in text and f"solver {command} --check" in text
    assert re.search(r"geometry\.\w+ = ", text)
