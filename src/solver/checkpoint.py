"""Checkpoint/restart of a load-stepped run: after every completed load step the state is
saved beside the result directory; a run started again with the same parameters on the same
number of ranks resumes from the last completed step.

Layout: `.<out_dir name>.checkpoint/` with `mesh.msh` (the mesh the run uses), `state.json`
(parameter hash, ranks, completed rows, load) and one `rank<r>.npz` per rank (the local arrays).
Each file is written to a temporary name and renamed, so a kill leaves the previous checkpoint.
"""

import hashlib
import json
import os
import shutil
from pathlib import Path

import numpy as np
from mpi4py import MPI


def parameter_hash(cfg):
    return hashlib.sha256(json.dumps(cfg, sort_keys=True, default=str).encode()).hexdigest()[:16]


class Checkpoint:
    def __init__(self, out_dir, cfg, comm=MPI.COMM_WORLD):
        out_dir = Path(out_dir)
        self.dir = out_dir.parent / f".{out_dir.name}.checkpoint"
        self.comm, self.key = comm, parameter_hash(cfg)
        if comm.rank == 0:
            self.dir.mkdir(parents=True, exist_ok=True)
        comm.barrier()

    @property
    def mesh_path(self):
        return self.dir / "mesh.msh"

    def _state_file(self):
        return self.dir / "state.json"

    def load(self):
        """(rows, load, arrays) of the last completed step, or None if there is no matching
        checkpoint (other parameters or rank count: it is discarded)."""
        state = None
        if self.comm.rank == 0 and self._state_file().exists():
            try:
                state = json.loads(self._state_file().read_text())
            except (OSError, ValueError):
                state = None
            if state and (state.get("key") != self.key or state.get("ranks") != self.comm.size):
                state = None
        state = self.comm.bcast(state, root=0)
        if state is None:
            return None
        with np.load(self.dir / f"rank{self.comm.rank}.npz") as data:
            arrays = {k: data[k] for k in data.files}
        return state["rows"], state["load"], arrays

    def save(self, rows, load, **arrays):
        tmp = self.dir / f"rank{self.comm.rank}.tmp.npz"
        np.savez(tmp, **arrays)
        os.replace(tmp, self.dir / f"rank{self.comm.rank}.npz")
        self.comm.barrier()
        if self.comm.rank == 0:
            tmp = self.dir / "state.tmp.json"
            tmp.write_text(json.dumps({"key": self.key, "ranks": self.comm.size, "load": load,
                                       "rows": rows}, default=float))
            os.replace(tmp, self._state_file())
        self.comm.barrier()

    def remove(self):
        self.comm.barrier()
        if self.comm.rank == 0:
            shutil.rmtree(self.dir, ignore_errors=True)
