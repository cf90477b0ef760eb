"""The one place that knows the difference between DOLFINx 0.5.2 (Debian 12) and 0.9 (Debian 13).

Everything else in the package imports its FEniCSx helpers from here. The differences are listed,
as measured on both releases, in `shared/design/notes/dolfinx-versions.md`.
"""

import numpy as np
import ufl
from mpi4py import MPI

import dolfinx
import dolfinx.fem
import dolfinx.fem.petsc  # noqa: F401  (0.9 does not load it with dolfinx.fem)
import dolfinx.geometry
import dolfinx.io
import dolfinx.mesh

DOLFINX_VERSION = tuple(int(v) for v in dolfinx.__version__.split(".")[:2])
LEGACY = DOLFINX_VERSION < (0, 7)  # 0.5/0.6: ufl elements, capital FunctionSpace, .vector

#: keyword names of the form-compiler / JIT options and of the scale in apply_lifting / set_bc
FC_KW = "form_compiler_params" if LEGACY else "form_compiler_options"
JIT_KW = "jit_params" if LEGACY else "jit_options"
SCALE_KW = "scale" if LEGACY else "alpha"

if not LEGACY:
    import basix.ufl


def _element(msh, family, degree, shape):
    if LEGACY:
        cell = msh.ufl_cell()
        if not shape:
            return ufl.FiniteElement(family, cell, degree)
        if len(shape) == 1:
            return ufl.VectorElement(family, cell, degree, dim=shape[0])
        return ufl.TensorElement(family, cell, degree, shape=tuple(shape))
    return basix.ufl.element(family, msh.basix_cell(), degree, shape=shape or None)


def quiet_jit_logging():
    """Remove the stderr handler that ffcx's import installs on the root logger (it calls
    `logging.basicConfig()`), through which every INFO record, e.g. the JIT compiler's gcc
    command lines, is printed. For applications (the CLI, the workflow's scripts), which
    configure logging themselves."""
    import logging
    import sys

    root = logging.getLogger()
    for h in list(root.handlers):
        if (type(h) is logging.StreamHandler and h.stream in (sys.stderr, sys.__stderr__) and h.formatter is not None
                and h.formatter._fmt == logging.BASIC_FORMAT):
            root.removeHandler(h)


def functionspace(msh, family, degree, shape=None):
    """Scalar (shape None), vector (shape (n,)) or tensor (shape (n, m)) space."""
    if LEGACY:
        return dolfinx.fem.FunctionSpace(msh, _element(msh, family, degree, shape))
    return dolfinx.fem.functionspace(msh, _element(msh, family, degree, shape))


def mixed_functionspace(msh, parts):
    """Mixed space from [(family, degree, shape), ...], e.g. Taylor-Hood P2^2 x P1."""
    elements = [_element(msh, f, k, s) for f, k, s in parts]
    if LEGACY:
        return dolfinx.fem.FunctionSpace(msh, ufl.MixedElement(elements))
    return dolfinx.fem.functionspace(msh, basix.ufl.mixed_element(elements))


def petsc_vec(u):
    """The PETSc vector that wraps a Function's values."""
    return u.vector if LEGACY else u.x.petsc_vec


def _physical_names():
    import gmsh

    return {gmsh.model.getPhysicalName(dim, tag): (dim, tag)
            for dim, tag in gmsh.model.getPhysicalGroups()}


def read_msh(path, comm=MPI.COMM_WORLD, gdim=2):
    """Read a gmsh .msh file: returns (mesh, cell_tags, facet_tags, names).

    `names` maps physical group name -> (dim, tag). Read on rank 0 and distributed. This avoids
    `gmshio.read_from_msh`, which is broken in 0.5.2 (serial and parallel). A file gmsh cannot
    read, or one without triangles, raises InputError("--mesh") on every rank.
    """
    import gmsh

    from dolfinx.io import gmshio

    from ..errors import InputError

    names, error = None, None
    if comm.rank == 0:
        gmsh.initialize(["-noenv"] if not LEGACY else [])
        gmsh.option.setNumber("General.Terminal", 0)
        try:
            gmsh.merge(str(path))
            if not len(gmsh.model.mesh.getElementsByType(2)[0]):
                error = "has no triangles"
        except Exception as err:   # gmsh raises plain Exception with its own message
            error = f"gmsh cannot read it ({str(err).strip() or 'unknown error'})"
        if error:
            gmsh.finalize()
    error = comm.bcast(error, root=0)
    if error:
        raise InputError("--mesh", str(path), error)
    if comm.rank == 0:
        try:
            names = _physical_names()
            msh, ct, ft = gmshio.model_to_mesh(gmsh.model, comm, 0, gdim=gdim)
        finally:
            gmsh.finalize()
    else:
        msh, ct, ft = gmshio.model_to_mesh(None, comm, 0, gdim=gdim)
    names = comm.bcast(names, root=0)
    return msh, ct, ft, names


def bb_tree(msh, tdim):
    if LEGACY:
        return dolfinx.geometry.BoundingBoxTree(msh, tdim)
    return dolfinx.geometry.bb_tree(msh, tdim)


def compute_collisions_points(tree, points):
    """Candidate cells (bounding-box collisions) of (n, 3) points."""
    if LEGACY:
        return dolfinx.geometry.compute_collisions(tree, points)
    return dolfinx.geometry.compute_collisions_points(tree, points)


def eval_at_points(u, points):
    """Values of Function `u` at (n, 3) points owned by this rank; NaN where not found here."""
    msh = u.function_space.mesh
    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    cand = compute_collisions_points(bb_tree(msh, msh.topology.dim), points)
    cells = dolfinx.geometry.compute_colliding_cells(msh, cand, points)
    size = u.function_space.element.value_size if hasattr(u.function_space.element, "value_size") \
        else int(np.prod(u.ufl_shape)) if u.ufl_shape else 1
    out = np.full((points.shape[0], max(size, 1)), np.nan)
    offsets = np.asarray(cells.offsets)
    found = np.flatnonzero(offsets[1:] > offsets[:-1])
    if len(found):     # one evaluation of all points, each in the first cell that holds it
        first = np.asarray(cells.array)[offsets[found]].astype(np.int32)
        out[found] = np.asarray(u.eval(points[found], first)).reshape(len(found), -1)
    return out


def quadrature_points(degree):
    """Reference-triangle quadrature points of the default scheme of `degree`."""
    import basix

    pts, _ = basix.make_quadrature(basix.CellType.triangle, degree)
    return pts


def expression_eval(expr, msh, cells):
    """Values of a compiled Expression at its points on `cells`: (n_cells, n_points·size)."""
    cells = np.asarray(cells, dtype=np.int32)
    return expr.eval(cells) if LEGACY else expr.eval(msh, cells)


def geometry_dofmap(msh):
    """Cell -> geometry node indices as a 2-D array on both versions."""
    dm = msh.geometry.dofmap
    if LEGACY:
        return dm.array.reshape(-1, dm.links(0).size) if dm.num_nodes else np.zeros((0, 3), int)
    return np.asarray(dm)


def cell_dofs(V):
    """Cell -> dof indices of the (scalar) space V as a 2-D array on both versions (the
    dofmap list is an AdjacencyList in 0.5, like the geometry dofmap)."""
    dm = V.dofmap.list
    if LEGACY:
        return dm.array.reshape(-1, V.dofmap.dof_layout.num_dofs)
    return np.asarray(dm)


def write_function_xdmf(path, msh, functions, t=0.0, mode="w"):
    """Write Functions to XDMF, interpolated to P1 first (0.9 refuses higher-degree output).

    The file is opened by its bare name from inside its folder: Open MPI's MPI-IO (which
    parallel HDF5 uses) copies the path into fixed-size buffers and aborts with "buffer
    overflow detected" on paths longer than about 250 characters, which the workflow's result
    folders reach."""
    import os
    from pathlib import Path

    from dolfinx.io import XDMFFile

    path = Path(path)
    here = os.getcwd()
    os.chdir(path.parent)
    try:
        with XDMFFile(msh.comm, path.name, mode) as xf:
            if mode == "w":
                xf.write_mesh(msh)
            for f in functions:
                shape = f.ufl_shape
                V1 = functionspace(msh, "Lagrange", 1, shape if shape else None)
                f1 = dolfinx.fem.Function(V1, name=f.name)
                f1.interpolate(f)
                xf.write_function(f1, t)
    finally:
        os.chdir(here)
