"""Numbers of the dofs that do not depend on how the mesh is partitioned over the ranks, so
that a checkpoint written on one partition is read on another (the graph partitioner does not
give the same partition twice, and another rank count gives another one anyway).

A dof of a P1 or P2 Lagrange space on the triangles of a mesh read from a file sits at a mesh
node (a vertex) or at the middle of an edge. It is named by the node's index in the file, or
by the pair of the edge's end nodes, with its field and component. The two faces of a slit
have their own nodes, so their dofs get their own numbers.
"""

import numpy as np
from mpi4py import MPI

from . import compat as C

#: the vertices at the ends of edge k of the reference triangle (basix), whose P2 dof is 3 + k
EDGES = ((1, 2), (0, 2), (0, 1))


def node_numbers(msh):
    """(cells, 3) int64: the file index of each local cell's vertices, and the number of nodes
    in the file."""
    inputs = np.asarray(msh.geometry.input_global_indices, dtype=np.int64)
    nodes = inputs[C.geometry_dofmap(msh)[:, :3]]
    return nodes, msh.comm.allreduce(int(inputs.max(initial=-1)) + 1, op=MPI.MAX)


def space_keys(V, parent, n_dofs, field, n_fields):
    """Keys of the dofs of the (collapsed) Lagrange space V, of degree 1 or 2, written into a
    new int64 array of n_dofs at the positions `parent` (V's unrolled dofs in the space whose
    state is saved). Raises RuntimeError if two cells disagree on a dof's key."""
    nodes, n = node_numbers(V.mesh)
    cells = C.cell_dofs(V)
    where = [nodes[:, i] for i in range(3)]
    if cells.shape[1] == 6:
        where += [n + np.minimum(nodes[:, a], nodes[:, b]) * n + np.maximum(nodes[:, a], nodes[:, b])
                  for a, b in EDGES]
    elif cells.shape[1] != 3:
        raise RuntimeError(f"dof keys: {cells.shape[1]} dofs per cell (P1 or P2 triangles only)")
    point = np.stack(where, axis=1)                      # (cells, dofs per cell)
    bs = V.dofmap.index_map_bs
    keys = np.full(n_dofs, -1, dtype=np.int64)
    parent = np.asarray(parent)
    for comp in range(bs):
        unrolled = cells * bs + comp
        k = (point * bs + comp) * n_fields + field
        keys[parent[unrolled]] = k
        if np.any(keys[parent[unrolled]] != k):
            raise RuntimeError("dof keys: the cells of a dof give it different nodes")
    return keys


def state_keys(W, mixed, n_dofs):
    """Keys of the first n_dofs dofs of W (a blocked Lagrange space, or the mixed (u, p) one)."""
    if mixed:
        keys = np.full(len(W.dofmap.index_map.ghosts) + W.dofmap.index_map.size_local, -1, dtype=np.int64)
        for i in range(2):
            V, parent = W.sub(i).collapse()
            keys = np.maximum(keys, space_keys(V, parent, len(keys), i, 2))
    else:
        n = (W.dofmap.index_map.size_local + len(W.dofmap.index_map.ghosts)) * W.dofmap.index_map_bs
        keys = space_keys(W, np.arange(n), n, 0, 1)
    return keys[:n_dofs]


def localize(parts, keys_name, values_name, keys):
    """Values (in the order of `keys`) of the array `values_name` that the saved `parts` (one
    dict of arrays per rank that wrote them) hold at the dofs named in their `keys_name`.
    Raises KeyError naming the first key that no part holds."""
    saved_keys = np.concatenate([p[keys_name] for p in parts])
    saved = np.concatenate([p[values_name] for p in parts])
    order = np.argsort(saved_keys, kind="stable")
    sorted_keys = saved_keys[order]
    at = np.clip(np.searchsorted(sorted_keys, keys), 0, max(len(sorted_keys) - 1, 0))
    missing = sorted_keys[at] != keys if len(sorted_keys) else np.ones(len(keys), bool)
    if np.any(missing):
        raise KeyError(f"dof key {int(keys[np.argmax(missing)])} of {values_name} is in no saved part")
    return saved[order[at]]
