"""Result directories written atomically (with their checksums, see `integrity`), and the
table/sidecar writers every run uses."""

import json
import math
import shutil
import tempfile
from contextlib import contextmanager
from pathlib import Path

from mpi4py import MPI


@contextmanager
def atomic_directory(out_dir, comm=MPI.COMM_WORLD):
    """Yield a scratch directory beside `out_dir`; on success it replaces `out_dir`, on any
    exception it is removed, so a run never leaves a half-written result."""
    out_dir = Path(out_dir)
    work = None
    if comm.rank == 0:
        out_dir.parent.mkdir(parents=True, exist_ok=True)
        work = tempfile.mkdtemp(prefix=f".{out_dir.name}.", dir=out_dir.parent)
    work = Path(comm.bcast(work, root=0))
    try:
        yield work
        comm.barrier()
        if comm.rank == 0:
            from .integrity import write_sums

            write_sums(work)       # last: a result without intact sums is rebuilt
            if out_dir.exists():
                shutil.rmtree(out_dir)
            work.rename(out_dir)
        comm.barrier()
    finally:
        if comm.rank == 0 and work.exists():
            shutil.rmtree(work, ignore_errors=True)


def _fmt(x):
    if isinstance(x, str):
        return x
    return str(x) if isinstance(x, int) else f"{x:.10g}"


def write_table(path, columns, rows):
    """CSV of dict rows (missing entries as nan), numbers to 10 significant digits."""
    with open(path, "w") as f:
        f.write(",".join(columns) + "\n")
        for r in rows:
            f.write(",".join(_fmt(r.get(c, math.nan)) for c in columns) + "\n")


def write_json(path, obj):
    Path(path).write_text(json.dumps(obj, indent=2, default=float))
