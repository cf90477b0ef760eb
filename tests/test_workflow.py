"""The workflow: study expansion, config validation before any job starts, the smoke
workflow end to end (every figure built, nothing rerun without a change, exactly the affected
jobs rerun after one), and failures recorded as results."""

import copy
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
import yaml

from solver.cases import study as S

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = [sys.executable, "-m", "snakemake"]
SMOKE = yaml.safe_load((ROOT / "config" / "smoke.yaml").read_text())
DEFAULT = yaml.safe_load((ROOT / "config.yaml").read_text())


def snakemake(args, workdir, timeout=900):
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1"}
    return subprocess.run(SNAKEMAKE + ["-s", str(ROOT / "Snakefile"), "--directory", str(workdir)] + args,
                          capture_output=True, text=True, env=env, timeout=timeout)


def _with(cfg, key, value):
    cfg = copy.deepcopy(cfg)
    S.set_dotted(cfg, key, value)
    return cfg


@pytest.mark.parametrize("study, needle", [
    ({"fidelty": "quick"}, "fidelty"),                                     # schema: unknown key
    ({"fidelity": "ultra"}, "ultra"),                                      # schema: enum
    ({"jcurves": {"x": {"base": {"geometry": {"a": 0.7}}}}}, "invalid jcurves.x: geometry.a"),  # solver ranges
    (_with(SMOKE, "phasefield.cross.base.fracture.eps", 0.5), "invalid phasefield.cross: fracture.eps"),
    (_with(SMOKE, "figures.smoke_modemap.panels", [{"kind": "modemap", "jcurves": "layer"}]),
     "Gc_over_mu"),
    (_with(SMOKE, "figures.smoke_jcurves.panels", [{"kind": "G", "jcurves": "nosuch"}]),
     "invalid figures.smoke_jcurves.panels[0].jcurves = 'nosuch'"),
    (_with(SMOKE, "figures.smoke_jcurves.panels", [{"kind": "pie", "jcurves": "layer"}]), "pie"),
    (_with(SMOKE, "figures.mesh", {"panels": [{"kind": "G", "jcurves": "layer"}]}), "figures.mesh"),
    (_with(SMOKE, "fidelities", {"smoke": {"h_tip": 0.005, "num": 6}}), "h_over_eps"),
    (_with(SMOKE, "jcurves.layer.base.stretches", {"values": [1.01, float("nan")]}),
     "invalid jcurves.layer: stretches.values"),                              # planned no job
])
def test_bad_config_stops_before_any_job(tmp_path, study, needle):
    cfg = tmp_path / "bad.yaml"
    cfg.write_text(yaml.safe_dump(study))
    res = snakemake(["-j1", "--configfile", str(cfg)], tmp_path)
    assert res.returncode == 2
    errors = [line for line in (res.stdout + res.stderr).splitlines() if line.startswith("config error: ")]
    assert len(errors) == 1 and needle in errors[0], res.stdout + res.stderr     # one line, no traceback
    assert "Traceback" not in res.stderr and "File " not in res.stderr
    assert not (tmp_path / "results").exists()


def test_default_config_is_valid_and_builds_every_paper_figure(tmp_path):
    res = snakemake(["-n", "-j2", "--quiet", "rules"], tmp_path)
    assert res.returncode == 0, res.stderr[-2000:]
    # each line once: nothing configures the root logger while the Snakefile is read
    assert "INFO:snakemake.logging" not in res.stdout + res.stderr and "INFO:root" not in res.stderr
    assert set(DEFAULT["figures"]) >= {"fig1", "fig2", "fig3", "fig4", "fig5", "fig6", "modemap", "prediction"}
    only = snakemake(["-n", "-j2", "fig6"], tmp_path)     # a target per figure: J-curves only
    out = only.stdout + only.stderr
    assert only.returncode == 0 and "phasefield" not in out.split("Job stats")[1].split("total")[0]


def _figures(workdir, cfg):
    return [workdir / "results" / "figures" / f"{f}.{e}" for f in cfg["figures"] for e in ("png", "pdf", "csv")]


def _job_counts(text):
    stats = text.split("Job stats")[1]
    return {line.split()[0]: int(line.split()[1]) for line in stats.splitlines()[3:]
            if len(line.split()) == 2 and line.split()[1].isdigit()}


def _terminal_sigint():
    # SIGINT as a terminal's Ctrl-C finds it: a suite started in the background by a
    # non-interactive shell (`cmd &`, as CI scripts do) inherits SIGINT ignored, exec keeps it
    # ignored, and the Snakemake under test and its jobs would then run on to the end
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def test_smoke_workflow_builds_the_figures(tmp_path):
    """The whole smoke graph, interrupted once and continued; then the figures, the report,
    the cluster profile, nothing left to do, a corrupted result and mesh rebuilt, and exactly
    the affected jobs rerun after a parameter change."""
    smoke = ["--configfile", str(ROOT / "config" / "smoke.yaml")]
    total = _job_counts(snakemake(["-n", "-j2", "--quiet", "rules", *smoke], tmp_path).stdout)["total"]
    # interrupted once a few jobs are done: SIGINT to the process group, as Ctrl-C in a
    # terminal sends it (the running jobs die with Snakemake) ...
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1"}
    log = tmp_path / "interrupted.log"
    with open(log, "w") as out:
        proc = subprocess.Popen(SNAKEMAKE + ["-s", str(ROOT / "Snakefile"), "--directory", str(tmp_path),
                                             "-j2", *smoke], stdout=out, stderr=subprocess.STDOUT, env=env,
                                start_new_session=True, preexec_fn=_terminal_sigint)
        deadline = time.time() + 300
        while (sum(line.startswith("Finished jobid") for line in log.read_text().splitlines()) < 4
               and proc.poll() is None and time.time() < deadline):
            time.sleep(0.5)
        os.killpg(proc.pid, signal.SIGINT)
        proc.wait(timeout=300)
    text = log.read_text()             # complete now that the run has ended
    done = sum(line.startswith("Finished jobid") for line in text.splitlines())
    assert proc.returncode != 0 and "(100%) done" not in text and done >= 4, \
        f"not interrupted as meant ({done} done)"
    # ... continues where it stopped (after `--unlock`: an interrupted Snakemake keeps its lock);
    # the finished jobs are not run again, the killed ones are (rerun-incomplete)
    assert snakemake(["--unlock", *smoke], tmp_path).returncode == 0
    res = snakemake(["-j2", *smoke], tmp_path)
    assert res.returncode == 0, res.stderr[-3000:]
    assert _job_counts(res.stdout + res.stderr)["total"] <= total - done
    for f in _figures(tmp_path, SMOKE):
        assert f.stat().st_size > 300, f
    # results record parameters, versions and status
    pf = next((tmp_path / "results" / "runs" / "phasefield").rglob("phasefield.json"))
    side = json.loads(pf.read_text())
    assert side["status"] in ("ok", "failed", "timeout") and side["versions"]["dolfinx"]
    # the J-curves predict the vertical arm for ν = 0.4995, D/H = 10; the smoke phase field grows it
    pred = pd.read_csv(tmp_path / "results" / "figures" / "smoke_phasefield.csv")
    row = pred[pred.panel.str.contains("prediction")].iloc[0]
    assert row.predicted_arm == "V" and row.pf_arm == "V"
    # the HTML report of the figures
    rep = snakemake(["--report", str(tmp_path / "report.html"), "--configfile",
                     str(ROOT / "config" / "smoke.yaml")], tmp_path)
    assert rep.returncode == 0, rep.stderr[-2000:]
    assert (tmp_path / "report.html").stat().st_size > 100_000
    # the cluster profile resolves the same graph (dry run: nothing is submitted)
    slurm = snakemake(["-n", "--profile", str(ROOT / "profiles" / "slurm"), "--configfile",
                       str(ROOT / "config" / "smoke.yaml")], tmp_path)
    assert slurm.returncode == 0 and "Nothing to be done" in slurm.stdout + slurm.stderr, slurm.stderr[-2000:]
    # a second run has nothing to do
    again = snakemake(["-j2", "-n", "--configfile", str(ROOT / "config" / "smoke.yaml")], tmp_path)
    assert again.returncode == 0 and "Nothing to be done" in again.stdout + again.stderr
    # a truncated result and a corrupted mesh are detected and rebuilt, with what uses them (the
    # J-curve on the mesh reruns too); the plan says so and changes nothing; nothing is deleted
    # at parse time
    hist = next((tmp_path / "results" / "runs" / "phasefield").rglob("kin=axisymmetric/**/history.csv"))
    hist.write_text(hist.read_text()[:40])
    mesh = next((tmp_path / "results" / "meshes").glob("crack=cross-near-plate*.msh"))
    with open(mesh, "r+b") as f:
        f.seek(200)
        f.write(b"garbage")
    corrupted = mesh.read_bytes()
    plan = snakemake(["-n", "-j2", "--quiet", "rules", *smoke], tmp_path)
    assert plan.stdout.count("would be rebuilt (dry run)") == 2, plan.stdout[-2000:]
    planned = _job_counts(plan.stdout)
    assert planned["mesh"] == 1 and planned["jcurve"] == 1 and planned["phasefield"] == 1, planned
    assert mesh.read_bytes() == corrupted and hist.exists()      # a dry run only reports
    fixed = snakemake(["-j2", *smoke], tmp_path)
    assert fixed.returncode == 0, fixed.stderr[-3000:]
    counts = _job_counts(fixed.stdout + fixed.stderr)
    assert counts["mesh"] == 1 and counts["jcurve"] == 1 and counts["phasefield"] == 1, counts
    assert "integrity:" not in snakemake(["-n", "-j2", *smoke], tmp_path).stdout
    # a changed parameter reruns exactly the affected jobs: the phase-field case and the one
    # figure drawing it (its result directory is a new one; the J-curves are untouched)
    changed = tmp_path / "changed.yaml"
    changed.write_text(yaml.safe_dump(_with(SMOKE, "phasefield.chip.base.fracture.sigma_ts", 1.1), sort_keys=True))
    plan = snakemake(["-n", "-j2", "--quiet", "rules", "--configfile", str(changed)], tmp_path)
    assert _job_counts(plan.stdout) == {"phasefield": 1, "figure": 1, "all": 1, "total": 3}, plan.stdout[-2000:]


@pytest.mark.mpi
def test_phase_field_jobs_run_under_mpirun_with_resources_ranks(tmp_path):
    """resources.phasefield_ranks: 2 runs each phase-field job as `mpirun -n 2 solver
    phasefield`; the outcome is that of the serial run (V arm first at λ = 1.02)."""
    cfg = copy.deepcopy(SMOKE)
    cfg["resources"] = {"phasefield_ranks": 2, "mpirun": "mpirun"}
    path = tmp_path / "mpi.yaml"
    path.write_text(yaml.safe_dump(cfg))
    res = snakemake(["smoke_phasefield", "-j2", "--configfile", str(path)], tmp_path)
    assert res.returncode == 0, res.stderr[-3000:]
    sides = [json.loads(p.read_text()) for p in (tmp_path / "results" / "runs" / "phasefield").rglob("phasefield.json")]
    assert len(sides) == 2 and all(s["status"] == "ok" and s["mesh"]["n_ranks"] == 2 for s in sides)
    cross = next(s for s in sides if s["parameters"]["geometry"]["crack"] == "cross")
    assert cross["first_growth"] == {"stretch": pytest.approx(1.02), "arm": "V"}
