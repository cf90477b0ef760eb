"""Test helpers: small meshes that need no gmsh geometry, meshed layer cases, the Griffith onset
measurement, and a run killed by SIGKILL and started again."""

import numpy as np
from mpi4py import MPI

from dolfinx import mesh

from solver.fem.domain import Domain


def rectangle_domain(L=2.0, H=1.0, nx=8, ny=4, comm=MPI.COMM_WORLD):
    """[0,L]x[0,H] triangles with boundary groups left, right, bottom, top."""
    msh = mesh.create_rectangle(comm, [[0.0, 0.0], [L, H]], [nx, ny], cell_type=mesh.CellType.triangle)
    marks = {"left": lambda x: np.isclose(x[0], 0.0), "right": lambda x: np.isclose(x[0], L),
             "bottom": lambda x: np.isclose(x[1], 0.0), "top": lambda x: np.isclose(x[1], H)}
    idx, val, names = [], [], {}
    for tag, (name, where) in enumerate(marks.items(), start=1):
        e = mesh.locate_entities_boundary(msh, 1, where)
        idx.append(e)
        val.append(np.full(len(e), tag, dtype=np.int32))
        names[name] = (1, tag)
    idx, val = np.concatenate(idx), np.concatenate(val)
    # corner facets belong to one group only; keep the first
    idx, first = np.unique(idx, return_index=True)
    ft = mesh.meshtags(msh, 1, idx.astype(np.int32), val[first])
    return Domain(msh, None, ft, names)


def layer_domain(tmpdir, **geometry):
    """(LayerGeometry, Domain) for a meshed layer case; mesh written under tmpdir."""
    import hashlib

    from solver.layer.geometry import LayerGeometry
    from solver.layer.mesh import build_mesh

    geom = LayerGeometry(**geometry)
    name = hashlib.sha1(repr(sorted(geometry.items())).encode()).hexdigest()[:12]
    path = f"{tmpdir}/{name}.msh"
    if MPI.COMM_WORLD.rank == 0:
        build_mesh(geom, path)
    MPI.COMM_WORLD.barrier()
    return geom, Domain.from_msh(path)


def tada_griffith(sigma, a, width, mat):
    """G of a centre crack 2a in a strip of the given width under remote tension σ, plane
    strain (Tada's finite-width factor, 0.1 % accurate), N/mm."""
    alpha = 2.0 * a / width
    F = (1 - 0.025 * alpha ** 2 + 0.06 * alpha ** 4) * np.sqrt(1.0 / np.cos(np.pi * alpha / 2))
    return np.pi * sigma ** 2 * a * (1 - mat.nu ** 2) / mat.youngs_modulus * F ** 2


def cracked_strip(tmpdir, eps, width=8.0, path=(0.0, 1.6), model="drucker-prager", ell=5.0,
                  h_over_eps=0.2, **pf_options):
    """(PhaseFieldSolver, Griffith traction σ_c in MPa, crack toughness N/mm) of the quarter of
    a width × width mm plane-strain strip with a centre crack 2a = 2 mm under a dead nominal
    traction (load t = σ on the top edge): neo-Hookean μ = 1 MPa, ν = 0.3, G_c = 1e-3 N/mm,
    h = h_over_eps·ε on the crack line x ∈ `path`. model "drucker-prager": strength-based,
    σ_hs = 1.5σ_ts, material length 3G_cE/(8σ_ts²) = ell·ε, toughness G_c; "none": classical
    AT1, toughness G_c (1 + 3h/(8ε)). σ_c makes Tada's G of the cut equal to G_c."""
    from solver.fem.conditions import Dirichlet, Traction
    from solver.physics.materials import NeoHookean
    from solver.physics.nucleation import ClassicalAT1, DruckerPragerNucleation, Strength
    from solver.fem.phasefield import PhaseFieldSolver
    from solver.physics.fracture import PhaseFieldModel

    a, Gc = 1.0, 1e-3
    h = h_over_eps * eps
    mat = NeoHookean(mu=1.0, nu=0.3)
    _, dom = layer_domain(tmpdir, D=width, H=width, crack="horizontal", a=a, h_tip=h, h_max=0.5,
                          r_tip=0.2, refine_paths=((path[0], 0.0, path[1], 0.0, h),))
    if model == "none":
        nuc = ClassicalAT1(Gc, eps, h)
        toughness = nuc.effective_toughness
    else:
        sts = np.sqrt(3 * Gc * mat.youngs_modulus / (8 * ell * eps))
        nuc = DruckerPragerNucleation(mat, Strength.from_values(sts, sigma_hs=1.5 * sts), Gc, eps, h)
        toughness = Gc
    model = PhaseFieldModel(mat, nuc, **{k: pf_options.pop(k) for k in ("eta", "eta_kappa", "volumetric")
                                         if k in pf_options})
    pf = PhaseFieldSolver(dom, model, [Dirichlet("sym_x", 0), Dirichlet("sym_y", 1)],
                          tractions=[Traction("top", (0.0, 1.0))], **pf_options)
    return pf, np.sqrt(Gc / tada_griffith(1.0, a, width, mat)), toughness


def griffith_onset(tmpdir, eps, ratios, model="drucker-prager", precrack="geometric",
                   ell=5.0, eta=1e-2, h_over_eps=0.2, run_length=None, progress=None):
    """When does a phase-field pre-crack start to run? The 8 mm strip of `cracked_strip`
    (a = 1 mm, h = h_over_eps·ε along 0 ≤ x ≤ a + 0.6 mm), with precrack "geometric" (the clean
    cut) or "profiled" (the cut with its AT1 damage profile, z = 0 within h of it). σ is raised
    so that Tada's G of the cut takes the values `ratios`·G_c in turn. Under dead load the crack
    runs through the strip at the first step past its onset (it does not converge, or its broken
    tip moves by more than `run_length`, mm, default 2h).
    Returns (last G/G_c reached without running, first G/G_c at which it ran, the crack's
    toughness, N/mm)."""
    from solver.errors import SolveError

    a, h = 1.0, h_over_eps * eps
    pf, sig_c, toughness = cracked_strip(tmpdir, eps, model=model, ell=ell, h_over_eps=h_over_eps,
                                         switch="lagged", eta=eta)
    if precrack == "profiled":
        pf.set_z(pf.crack_band([(0.0, 0.0, a, 0.0)]))
    tip = pf.broken_extent()[0] if precrack == "profiled" else a
    last = ran = None
    try:
        for g in ratios:
            try:
                pf.solve(np.sqrt(g) * sig_c)
            except SolveError:
                ran = g
                break
            if pf.broken_extent()[0] - tip > (2 * h if run_length is None else run_length):
                ran = g
                break
            last = g
            if progress:
                progress(f"eps {eps}: G/Gc = {g:.2f} holds, min z {pf.min_z():.3f}")
    finally:
        pf.destroy()
    return last, ran, toughness


MPI_ENV = {"OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1", "OMPI_MCA_btl": "^tcp"}


def kill_and_rerun(case, tmp_path, condition, within, after_kill=lambda: True, launcher=(), relauncher=None):
    """Run `solver phasefield` on `case` into tmp_path/killed (under `launcher`, e.g.
    mpirun -n 2), SIGKILL every process of it as soon as `condition()` holds (polled every
    0.05 s, for at most `within` seconds), as a node loss or a scheduler does, check
    `after_kill()`, and run the same command again (under `relauncher` if given); returns that
    second run's result."""
    import os
    import signal
    import subprocess
    import sys
    import time

    import yaml

    cfg = tmp_path / "case.yaml"
    cfg.write_text(yaml.safe_dump(case))
    cmd = [*launcher, sys.executable, "-m", "solver", "phasefield", "--config", str(cfg), "--quiet",
           "--out", str(tmp_path / "killed")]
    env = {**os.environ, **MPI_ENV, "OPENBLAS_NUM_THREADS": "1"}
    def processes():
        return [int(p) for p in subprocess.run(["pgrep", "-f", str(cfg)], capture_output=True,
                                               text=True).stdout.split()]

    def kill_all():
        # mpirun's ranks are not in its process group: each of them by its command line
        for pid in [proc.pid, *processes()]:
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass

    proc = subprocess.Popen(cmd, env=env)
    deadline = time.time() + within
    while time.time() < deadline and proc.poll() is None:
        if condition():
            kill_all()
            break
        time.sleep(0.05)
    proc.wait()
    assert proc.returncode == -signal.SIGKILL, "the run ended before it could be killed"
    for _ in range(50):
        if not processes():
            break
        time.sleep(0.1)
    assert not processes(), "processes of the killed run are still running"
    assert after_kill(), "the killed run left a half-written result"
    if relauncher is not None:
        cmd = [*relauncher, *cmd[len(launcher):]]
    return subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=3 * within)
