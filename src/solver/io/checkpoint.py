"""Checkpoint/restart of a load-stepped run: after every completed load step the state is
saved beside the result directory; a run started again with the same parameters resumes from
the last completed step. Each rank saves its own arrays with the partition-independent keys of
their dofs (`solver.fem.dofkeys`), and a resumed run reads them all and takes its own dofs, so
it may run on another partition (the partitioner does not repeat itself) or rank count.

Layout of `.<out_dir name>.checkpoint/`: `mesh.msh` (the mesh the run uses) and one folder per
saved step, `step-000012/`, holding `state.json` (parameter hash, ranks, dolfinx version,
completed rows, load) and one `rank<r>.npz` per rank (the local arrays). A step is written into
`step-000012.partial/` and renamed when every file is in it, so a checkpoint is one unit: a
kill at any moment leaves the previous complete step (the newest complete one is loaded, the
older and partial ones are removed at the next save). Earlier states that the run may need
again (a refined mesh going on from one of them) are folders `kept-000007/` of the same
`rank<r>.npz` form, written the same way; each saved step names the ones it relies on, and
the others are removed once a newer step is complete. Only these files are ever removed.
"""

import hashlib
import json
import re
import shutil
from pathlib import Path

import numpy as np
from mpi4py import MPI

from ..errors import InputError

_STEP = re.compile(r"^step-(\d{6})(\.partial)?$")
_KEPT = re.compile(r"^kept-(\d{6})(\.partial)?$")
# files of the earlier one-level layout (state.json + rank<r>.npz): known, never loaded
_LEGACY = re.compile(r"^(state(\.tmp)?\.json|rank\d+(\.tmp)?\.npz)$")


def _dolfinx_version():
    import dolfinx
    return dolfinx.__version__


def parameter_hash(cfg):
    return hashlib.sha256(json.dumps(cfg, sort_keys=True, default=str).encode()).hexdigest()[:16]


class Checkpoint:
    def __init__(self, out_dir, cfg, comm=MPI.COMM_WORLD):
        out_dir = Path(out_dir)
        self.dir = out_dir.parent / f".{out_dir.name}.checkpoint"
        self.comm, self.key = comm, parameter_hash(cfg)
        error = None
        if comm.rank == 0:
            foreign = [p.name for p in self.dir.iterdir() if not self._ours(p)] if self.dir.is_dir() else []
            if foreign or (self.dir.exists() and not self.dir.is_dir()):
                error = (f"{self.dir} exists and is not a checkpoint of this program "
                         f"({', '.join(foreign[:3]) or 'a file'}); move it away")
            else:
                self.dir.mkdir(parents=True, exist_ok=True)
        error = comm.bcast(error, root=0)
        if error:
            raise InputError("--out", str(out_dir), error)
        self.n = comm.bcast(max(self._steps(complete=False), default=0), root=0)
        self.meta = {}          # what the run saved beside the rows (save's `meta`), once loaded
        self.writer = None      # the dolfinx version that wrote the loaded step
        self.ranks = None       # the ranks of the run that wrote it

    @staticmethod
    def _ours(p):
        return p.name == "mesh.msh" or any(r.match(p.name) for r in (_STEP, _KEPT, _LEGACY))

    @property
    def mesh_path(self):
        return self.dir / "mesh.msh"

    def _steps(self, complete=True):
        """Numbers of the step folders (complete ones only, or partial ones too), rank 0."""
        if self.comm.rank != 0 or not self.dir.is_dir():
            return []
        return sorted(int(m[1]) for p in self.dir.iterdir() if (m := _STEP.match(p.name))
                      and (not complete or m[2] is None))

    def _step_dir(self, n, partial=False):
        return self.dir / (f"step-{n:06d}" + (".partial" if partial else ""))

    def load(self):
        """(rows, load, parts) of the last completed step, or None if there is no matching
        checkpoint (other parameters: it is discarded). `parts`: the arrays saved by each rank
        of the run that wrote it, a list of dicts, on every rank (the run takes its own dofs
        from them, on any partition and rank count)."""
        state, n = None, None
        for k in reversed(self._steps()):
            try:
                s = json.loads((self._step_dir(k) / "state.json").read_text())
            except (OSError, ValueError):
                continue
            if s.get("key") == self.key:
                state, n = s, k
            break
        state, n = self.comm.bcast((state, n), root=0)
        if state is None:
            return None
        self.ranks = state.get("ranks")
        parts = self._read_arrays(self._step_dir(n))
        if parts is None:
            return None
        self.meta = state.get("meta") or {}
        self.writer = state.get("dolfinx")
        return state["rows"], state["load"], parts

    def describe_writer(self):
        """Which dolfinx wrote the loaded step and which one reads it, in words."""
        wrote = f"dolfinx {self.writer}" if self.writer else "a dolfinx it did not record"
        return f"written with {wrote}, read with dolfinx {_dolfinx_version()}"

    def save(self, rows, load, meta=None, keep=(), **arrays):
        """Save the completed step (collective): every rank's arrays, the rows and `meta` (a
        JSON-able dict, `self.meta` after `load`), as one unit. `keep`: the numbers of the
        kept states (`save_kept`) this step relies on; the others are removed after it."""
        self.n += 1
        part = self._step_dir(self.n, partial=True)
        self._write_arrays(part, arrays)
        if self.comm.rank == 0:
            (part / "state.json").write_text(json.dumps(
                {"key": self.key, "ranks": self.comm.size, "dolfinx": _dolfinx_version(), "load": load,
                 "rows": rows, "meta": meta or {}}, default=float))
            part.rename(self._step_dir(self.n))
            self._delete_steps(before=self.n, keep=keep)   # older steps, unused kept states
        self.comm.barrier()

    def _kept_dir(self, k, partial=False):
        return self.dir / (f"kept-{k:06d}" + (".partial" if partial else ""))

    def save_kept(self, k, **arrays):
        """Keep the local arrays of an earlier state under the number `k` (collective), for a
        resumed run to take up with `load_kept` while a saved step names k in its `keep`."""
        part, done = self._kept_dir(k, partial=True), self._kept_dir(k)
        if self.comm.rank == 0:
            for p in (part, done):       # left by a run killed before a step named it
                shutil.rmtree(p, ignore_errors=True)
        self._write_arrays(part, arrays)
        if self.comm.rank == 0:
            part.rename(done)
        self.comm.barrier()

    def load_kept(self, k):
        """The arrays of the kept state k, one dict per rank that wrote them (as `load`), or
        None if they cannot be read (collective)."""
        return self._read_arrays(self._kept_dir(k))

    def _write_arrays(self, folder, arrays):
        """Create `folder` and write every rank's `arrays` into it (collective)."""
        if self.comm.rank == 0:
            folder.mkdir()
        self.comm.barrier()
        np.savez(folder / f"rank{self.comm.rank}.npz", **arrays)
        self.comm.barrier()

    def _read_arrays(self, folder):
        """The arrays of every rank that wrote `folder` (rank0.npz, rank1.npz, ... as many as
        the step's state.json says, else as many as there are), or None on every rank if any
        rank cannot read them all (collective)."""
        n = self.ranks or sum(1 for p in folder.glob("rank*.npz"))
        try:
            if not n:
                raise OSError(f"{folder}: no arrays")
            parts = []
            for r in range(n):
                with np.load(folder / f"rank{r}.npz") as data:
                    parts.append({name: data[name] for name in data.files})
        except (OSError, ValueError):
            parts = None
        return parts if self.comm.allreduce(parts is not None, op=MPI.LAND) else None

    def _delete_steps(self, before=None, keep=()):
        """Rank 0: remove the step folders (those numbered below `before` and the partial ones,
        or all), the kept states not in `keep` and the legacy layout's files; nothing else."""
        for p in self.dir.iterdir():
            m, kept = _STEP.match(p.name), _KEPT.match(p.name)
            if ((m and (before is None or int(m[1]) < before or m[2]))
                    or (kept and (kept[2] or int(kept[1]) not in keep)) or _LEGACY.match(p.name)):
                shutil.rmtree(p) if p.is_dir() else p.unlink()

    def discard_steps(self):
        """Remove the saved steps and kept states (collective), keeping the folder and its
        mesh: the run starts again on another mesh, which it writes to `mesh_path` next."""
        self.comm.barrier()
        if self.comm.rank == 0 and self.dir.is_dir():
            self._delete_steps()
        self.comm.barrier()

    def remove(self):
        """Remove the checkpoint's own files, then the folder if nothing else is in it."""
        self.comm.barrier()
        if self.comm.rank == 0 and self.dir.is_dir():
            for p in self.dir.iterdir():
                if self._ours(p):
                    shutil.rmtree(p, ignore_errors=True) if p.is_dir() else p.unlink(missing_ok=True)
            try:
                self.dir.rmdir()
            except OSError:
                pass
