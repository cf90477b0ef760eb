"""Fields carried from one mesh to another mesh of the same domain (a phase-field run refined
where its crack went goes on from a state of the coarser mesh instead of from λ = 1).

Every dof of a Lagrange space sits at a node, so a Function on the new mesh is the old one
interpolated by taking the old values at the new nodes. A node is evaluated a hair inside one
of its own cells, so that a node on a crack face takes the value of its own side of the crack
(the two faces of a slit share coordinates but not cells). Collective: the old and the new mesh
may be partitioned differently over the ranks, so every rank looks up every point on its part
of the old mesh and the values found are summed over the ranks.
"""

import numpy as np
from mpi4py import MPI

from . import compat as C

#: how far into one of its cells a node is evaluated, as a fraction of the way to the centroid
NUDGE = 1e-6


def node_points(V):
    """(n, 3) points, mm: the nodes of the (collapsed, scalar or blocked) Lagrange space V on
    this rank, owned and ghost, each moved NUDGE of the way to the centroid of a cell holding it."""
    X = V.tabulate_dof_coordinates()
    cells = C.cell_dofs(V)
    centroid = X[cells].mean(axis=1)
    holder = np.zeros(len(X), dtype=np.int64)
    holder[cells.ravel()] = np.repeat(np.arange(len(cells)), cells.shape[1])
    return X + NUDGE * (centroid[holder] - X)


def values_at(f, points, comm):
    """Values (n, value size) of Function f at this rank's (n, 3) points, wherever on the ranks
    of `comm` f's mesh holds them; NaN at a point that no rank's part of the mesh holds."""
    counts = comm.allgather(len(points))
    everyone = np.concatenate(comm.allgather(np.asarray(points, dtype=np.float64).reshape(-1, 3)))
    v = C.eval_at_points(f, everyone)
    found = np.isfinite(v).all(axis=1)
    total = np.where(found[:, None], v, 0.0)
    hits = found.astype(np.float64)
    comm.Allreduce(MPI.IN_PLACE, total, op=MPI.SUM)
    comm.Allreduce(MPI.IN_PLACE, hits, op=MPI.SUM)   # points on a partition edge: found twice
    start = sum(counts[: comm.rank])
    mine = slice(start, start + counts[comm.rank])
    with np.errstate(invalid="ignore", divide="ignore"):
        return total[mine] / hits[mine, None]


def carry(source, target, space=None, parent=None):
    """Set the dofs of Function `target` (or its sub-space `space` with the collapsed-to-parent
    map `parent`, as from `W.sub(i).collapse()`) to Function `source` on another mesh at their
    nodes. Returns the number of this rank's dofs left NaN (nodes outside the old mesh)."""
    V = target.function_space if space is None else space
    comm = V.mesh.comm
    values = values_at(source, node_points(V), comm)
    # a nudged point can miss every cell of the old mesh's partition by round-off (seen under
    # MPI at a node on a mirror line): there the node itself is looked up
    missed = np.isnan(values).any(axis=1)
    if comm.allreduce(int(missed.sum()), op=MPI.SUM):
        values[missed] = values_at(source, V.tabulate_dof_coordinates()[missed], comm)
    values = values.ravel()
    where = np.arange(len(values)) if parent is None else np.asarray(parent)[: len(values)]
    target.x.array[where] = values[: len(where)]
    target.x.scatter_forward()
    return int(np.isnan(values).sum())
