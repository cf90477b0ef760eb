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


def layer_domain(tmpdir, **geometry):
    """(LayerGeometry, Domain) for a meshed layer case; mesh written under tmpdir."""
    import hashlib

    from solver.geometry import LayerGeometry, build_mesh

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
