"""The skeleton every run follows, J-curve or phase field:

    check --out → scratch folder → mesh (or --mesh) → domain, checked against the geometry
    → solve over λ, one table row per stretch → fields and pictures → table + sidecar
    → rename into place

A run kind is a `Run` subclass that fills in the steps; `execute` does the rest and writes the
one sidecar format: `kind`, `status` (ok | failed | timeout | unresolved | invalid), `reason`,
`last_stretch` (λ of the last row), `parameters` (the resolved case), `material`, `mesh`
(statistics), `columns`, `timings`, `wall_time` (s), `versions`, plus what the kind adds.
A solve that fails is data: its rows up to there and the reason are written.
"""

import time
from pathlib import Path

from mpi4py import MPI

from ..errors import Limit, SolveError
from ..fem.domain import Domain
from ..io.output import atomic_directory, check_out_dir, write_json, write_table
from ..io.provenance import versions
from ..layer.mesh import build_mesh, check_layer_mesh


class Stop(Exception):
    """Raised by a run while it records a step, to end the run by what it found."""

    def __init__(self, status, reason):
        super().__init__(reason)
        self.status, self.reason = status, reason


class Run:
    """One run kind; `execute` calls, in this order: `prepare(out_dir)`, `mesh_source(given,
    work)` (the mesh to load: --mesh, or built at `mesh_target(work)`), `setup(domain)`,
    `solve(progress)` (raises Stop, SolveError or TimeLimit to end early), `write_fields(work)`,
    `describe()` (the kind's sidecar entries), `destroy()`, then `finish()` once the result is
    in place."""

    kind = table = sidecar_name = None

    def __init__(self, cfg, geometry, material, comm=MPI.COMM_WORLD):
        self.cfg, self.geometry, self.material, self.comm = cfg, geometry, material, comm
        self.rows, self.columns = [], []

    def prepare(self, out_dir):
        pass

    def mesh_target(self, work):
        return Path(work) / "mesh.msh"

    def mesh_source(self, given, work):
        """(path, build): the mesh --mesh gave, else the one built at mesh_target(work)."""
        return (given, False) if given is not None else (self.mesh_target(work), True)

    def setup(self, domain):
        raise NotImplementedError

    def solve(self, progress):
        raise NotImplementedError

    def ok_reason(self):
        return "reached the last stretch"

    def limit_reason(self, err):
        return err.reason

    def failure_reason(self, err):
        return err.reason

    def write_fields(self, work):
        pass

    def describe(self):
        return {}

    def destroy(self):
        pass

    def finish(self):
        pass

    def restart(self, geometry, path):
        """Solve again from λ = 1 on the mesh of `geometry` built at `path` (a retry on
        another mesh): the solver is destroyed, the rows dropped, `setup` run on the new mesh."""
        self.destroy()
        self.geometry, self.rows = geometry, []
        self.setup(self.load_mesh(geometry, path, build=True))

    def load_mesh(self, geometry, path, build):
        """The Domain of the layer mesh at `path` (built there from `geometry` first if `build`
        and absent), checked against `geometry`; sets `mesh_path` and `mesh_stats`."""
        built = None
        if build:
            if self.comm.rank == 0 and not Path(path).exists():
                built = build_mesh(geometry, path)
            built = self.comm.bcast(built, root=0)
        domain = Domain.from_msh(path, self.comm)
        check_layer_mesh(domain, geometry, path)
        stats = domain.statistics()
        if built:
            stats.update({k: v for k, v in built.items() if k not in stats})
        self.mesh_path, self.mesh_stats = Path(path), stats
        return domain


def execute(run, out_dir, mesh_path=None, progress=print):
    """Run `run` into `out_dir` (module docstring); returns the sidecar dict."""
    t_start = time.perf_counter()
    comm = run.comm
    check_out_dir(out_dir)
    run.prepare(out_dir)
    say = progress if progress and comm.rank == 0 else None
    with atomic_directory(out_dir, comm) as work:
        run.work = work
        domain = run.load_mesh(run.geometry, *run.mesh_source(mesh_path, work))
        run.setup(domain)
        try:
            run.solve(say)
            status, reason = "ok", run.ok_reason()
        except Stop as stop:
            status, reason = stop.status, stop.reason
        except Limit as err:
            status, reason = err.status, run.limit_reason(err)
        except SolveError as err:
            status, reason = "failed", run.failure_reason(err)
        run.write_fields(work)
        sidecar = {"kind": run.kind, "status": status, "reason": reason,
                   "last_stretch": run.rows[-1]["stretch"] if run.rows else 1.0,
                   "parameters": run.cfg, "material": run.material.describe(), "mesh": run.mesh_stats,
                   "columns": run.columns, **run.describe(),
                   "wall_time": time.perf_counter() - t_start, "versions": versions()}
        run.destroy()
        if comm.rank == 0:
            write_table(work / run.table, run.columns, run.rows)
            write_json(work / run.sidecar_name, sidecar)
    run.finish()
    return sidecar


def record_invalid(kind, columns, case, out_dir, reason):
    """Write the result of a case that could not run (status "invalid", the reason, no rows),
    so that a workflow completes and its figures say what failed. kind: a Run subclass."""
    with atomic_directory(out_dir, MPI.COMM_SELF) as work:
        write_table(work / kind.table, columns, [])
        write_json(work / kind.sidecar_name, {
            "kind": kind.kind, "status": "invalid", "reason": reason, "last_stretch": 1.0,
            "parameters": case, "columns": columns, "versions": versions()})
