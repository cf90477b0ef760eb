"""Small meshes for tests that need no gmsh geometry."""

import numpy as np
from mpi4py import MPI

from dolfinx import mesh

from solver.domain import Domain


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
