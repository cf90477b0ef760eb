"""gmsh meshing of a layer geometry (`solver.layer.geometry.LayerGeometry`): the boundary of
its crack configuration's model, the size fields of the module docstring of `geometry`, the
slit of a half model, physical groups with fixed tags, statistics. Lengths in mm.

Physical groups (dim 1, facets), with fixed tags in `PHYSICAL_TAGS` because dolfinx's gmsh
reader gives tags, not names (the groups of each configuration: `solver.layer.cracks`), and
the surface group `layer` (dim 2).
"""

from pathlib import Path

import gmsh
import numpy as np
from mpi4py import MPI

from ..errors import InputError
from .geometry import LayerGeometry

# Fixed physical tags so that dolfinx meshtags values can be mapped back to names.
PHYSICAL_TAGS = {
    "layer": 1,
    "sym_x": 11, "sym_y": 12, "crack_h": 13, "crack_v": 14, "top": 15, "right": 16,
    "bottom": 17, "crack_h_upper": 18, "crack_h_lower": 19,
}
_SLIT_TMP, _OPEN_POINT_TMP = 91, 92   # groups only used to drive Plugin(Crack)


def _add_physical(dim, tags, name, tag=None):
    tag = gmsh.model.addPhysicalGroup(dim, list(tags), PHYSICAL_TAGS[name] if tag is None else tag)
    gmsh.model.setPhysicalName(dim, tag, name)
    return tag


def _build_model(geom):
    """Create the geometry and physical groups; return {tip name: point tag}."""
    g = gmsh.model.geo
    loop = geom.config.boundary(geom)
    pts = [g.addPoint(x, y, 0.0) for (x, y), _ in loop]
    curves = {}
    lines = []
    for i, (_, name) in enumerate(loop):
        lines.append(g.addLine(pts[i], pts[(i + 1) % len(pts)]))
        curves.setdefault(name, []).append(lines[-1])
    surface = g.addPlaneSurface([g.addCurveLoop(lines)])
    point_of = {xy: p for (xy, _), p in zip(loop, pts)}
    slit = None
    if geom.config.slit:
        # Slit from the crossing point on x=0 to the tip; tangent +x so that the Crack
        # plugin's positive side (normal = z x t = +y) is the upper face.
        tip_pt = g.addPoint(geom.a, geom.yc, 0.0)
        point_of[(geom.a, geom.yc)] = tip_pt
        slit = g.addLine(point_of[(0.0, geom.yc)], tip_pt)
    g.synchronize()
    if slit is not None:
        gmsh.model.mesh.embed(1, [slit], 2, surface)
        gmsh.model.addPhysicalGroup(1, [slit], _SLIT_TMP)
        gmsh.model.addPhysicalGroup(0, [point_of[(0.0, geom.yc)]], _OPEN_POINT_TMP)
    for name, tags in curves.items():
        _add_physical(1, tags, name)
    _add_physical(2, [surface], "layer")
    return {tip.name: point_of[tip.point] for tip in geom.tips()}


def _threshold(field_in, h, r, geom):
    """Threshold implementing h(r) = min(h_max, h + grading * max(0, r - r_plateau))."""
    f = gmsh.model.mesh.field
    t = f.add("Threshold")
    f.setNumber(t, "InField", field_in)
    f.setNumber(t, "SizeMin", h)
    f.setNumber(t, "SizeMax", geom.h_coarse)
    f.setNumber(t, "DistMin", r)
    f.setNumber(t, "DistMax", r + (geom.h_coarse - h) / geom.grading)
    return t


def _segment_distance(x0, y0, x1, y1):
    """MathEval expression of the distance to segment (x0,y0)-(x1,y1) (no model entity needed,
    so the path does not constrain the mesh)."""
    dx, dy = x1 - x0, y1 - y0
    L2 = dx * dx + dy * dy
    if L2 == 0.0:
        return f"sqrt((x-({x0!r}))^2+(y-({y0!r}))^2)"
    t = f"max(0,min(1,((x-({x0!r}))*({dx!r})+(y-({y0!r}))*({dy!r}))/({L2!r})))"
    return f"sqrt((x-({x0!r})-({dx!r})*{t})^2+(y-({y0!r})-({dy!r})*{t})^2)"


def _size_fields(geom, tip_points):
    f = gmsh.model.mesh.field
    const = f.add("MathEval")           # h_max everywhere (the only field for 'none')
    f.setString(const, "F", repr(geom.h_coarse))
    fields = [const]
    if tip_points:
        dist = f.add("Distance")
        f.setNumbers(dist, "PointsList", sorted(tip_points.values()))
        fields.append(_threshold(dist, geom.h_tip, geom.r_plateau, geom))
    for x0, y0, x1, y1, h in geom.refine_paths + geom.corner_paths():
        dist = f.add("MathEval")
        f.setString(dist, "F", _segment_distance(float(x0), float(y0), float(x1), float(y1)))
        fields.append(_threshold(dist, float(h), geom.plateau(float(h)), geom))
    field_min = f.add("Min")
    f.setNumbers(field_min, "FieldsList", fields)
    f.setAsBackgroundMesh(field_min)


def _triangles():
    """(triangle node tags (n,3), triangle node rows (n,3), node coordinates (m,2))."""
    _, tri = gmsh.model.mesh.getElementsByType(2)
    tags, xyz, _ = gmsh.model.mesh.getNodes()
    tags = np.asarray(tags, dtype=np.int64)
    row = np.full(tags.max() + 1, -1, dtype=np.int64)
    row[tags] = np.arange(tags.size)
    tri = np.asarray(tri, dtype=np.int64).reshape(-1, 3)
    return tri, row[tri], np.asarray(xyz).reshape(-1, 3)[:, :2]


def _face_side(lines, tri, tri_rows, xy, yc):
    """+1 / -1 if every line element (n,2) has exactly one adjacent triangle and it lies
    above / below y = yc; 0 otherwise (slit not open, or mixed sides)."""
    near = np.flatnonzero(np.isin(tri, lines).any(axis=1))   # only triangles at the slit
    owners = {}
    for k in near:
        for i in range(3):
            owners.setdefault(frozenset((tri[k, i], tri[k, (i + 1) % 3])), []).append(k)
    sides = set()
    for n1, n2 in lines:
        own = owners.get(frozenset((n1, n2)), [])
        if len(own) != 1:
            return 0
        sides.add(1 if xy[tri_rows[own[0]], 1].mean() > yc else -1)
    return sides.pop() if len(sides) == 1 else 0


def _open_slit(geom):
    """Duplicate the slit nodes (except the tip) with Plugin(Crack) and name the two faces."""
    gmsh.plugin.setNumber("Crack", "Dimension", 1)
    gmsh.plugin.setNumber("Crack", "PhysicalGroup", _SLIT_TMP)
    # The crossing point on x=0 is in the open boundary so it is duplicated too (the slit
    # opens at x=0); the tip, the other end of the slit, stays shared.
    gmsh.plugin.setNumber("Crack", "OpenBoundaryPhysicalGroup", _OPEN_POINT_TMP)
    gmsh.plugin.setNumber("Crack", "NormalX", 0)
    gmsh.plugin.setNumber("Crack", "NormalY", 0)
    gmsh.plugin.setNumber("Crack", "NormalZ", 1)
    gmsh.plugin.run("Crack")
    faces = gmsh.model.getEntitiesForPhysicalGroup(1, _SLIT_TMP)  # original + new curve
    gmsh.model.removePhysicalGroups([(1, _SLIT_TMP), (0, _OPEN_POINT_TMP)])
    tri, tri_rows, xy = _triangles()
    named = {}
    for c in faces:
        _, elems = gmsh.model.mesh.getElementsByType(1, int(c))
        lines = np.asarray(elems, dtype=np.int64).reshape(-1, 2)
        side = _face_side(lines, tri, tri_rows, xy, geom.yc)
        named.setdefault({1: "crack_h_upper", -1: "crack_h_lower"}.get(side), []).append(int(c))
    if sorted(named) != ["crack_h_lower", "crack_h_upper"] or len(faces) != 2:
        raise RuntimeError(f"gmsh Plugin(Crack) did not open the slit (faces: {named})")
    for name, tags in named.items():
        _add_physical(1, tags, name)


def _statistics(geom):
    tri, idx, xy = _triangles()
    p = xy[idx]                                                 # (n, 3, 2)
    edges = np.linalg.norm(p - np.roll(p, -1, axis=1), axis=2)  # (n, 3)
    stats = {"n_nodes": int(np.unique(tri).size), "n_triangles": int(len(tri)),
             "h_min": float(edges.min()), "h_max": float(edges.max()), "h_tip_actual": {}}
    for tip in geom.tips():
        # The tip is a model point, hence a mesh node (shared by both slit faces).
        node = np.argmin(np.hypot(*(xy - np.asarray(tip.point)).T))
        touching = np.any(idx == node, axis=1)
        stats["h_tip_actual"][tip.name] = float(edges[touching].max())
    return stats


def build_mesh(geom: LayerGeometry, path, verbose=False) -> dict:
    """Mesh `geom` with gmsh and write it to `path` (.msh, format 4.1). Returns mesh statistics
    {"n_nodes", "n_triangles", "h_min", "h_max" (actual min/max edge length, mm),
    "h_tip_actual" (max edge length of the triangles touching each tip, mm, dict by tip name)}.

    Linear triangles (Frontal-Delaunay), sizes from the Threshold law in the module docstring.
    Runs gmsh from initialize to finalize, so it must not be called while the caller has gmsh
    initialised; it is safe to call many times in one process.
    """
    geom.validate()
    path = Path(path)
    if path.suffix != ".msh":
        raise InputError("path", str(path), "a file name ending in .msh")
    path.parent.mkdir(parents=True, exist_ok=True)
    gmsh.initialize(readConfigFiles=False)
    try:
        gmsh.option.setNumber("General.Terminal", 1 if verbose else 0)
        gmsh.model.add("layer")
        tip_points = _build_model(geom)
        _size_fields(geom, tip_points)
        for name, value in (("MeshSizeExtendFromBoundary", 0), ("MeshSizeFromPoints", 0),
                            ("MeshSizeFromCurvature", 0), ("MeshSizeMax", geom.h_coarse),
                            ("Algorithm", 6), ("ElementOrder", 1), ("RecombineAll", 0),
                            ("MshFileVersion", 4.1), ("Binary", 0), ("SaveAll", 0)):
            gmsh.option.setNumber("Mesh." + name, value)
        gmsh.model.mesh.generate(2)
        if geom.config.slit:
            _open_slit(geom)
        # Contiguous node tags 1..N: dolfinx's gmsh reader requires them (meshing and the
        # Crack plugin can leave gaps).
        gmsh.model.mesh.renumberNodes()
        gmsh.model.mesh.renumberElements()
        stats = _statistics(geom)
        gmsh.write(str(path))
        return stats
    finally:
        gmsh.finalize()


def check_layer_mesh(domain, geom, path):
    """InputError("--mesh") unless the mesh read from `path` is one of `geom`: its boundary
    groups and its extent (x, y bounds of the meshed model, mm)."""
    missing = sorted(geom.boundary_groups() - set(domain.boundary_names()))
    if missing:
        raise InputError("--mesh", str(path), f"is not a mesh of this geometry (crack = "
                         f"{geom.crack!r}): it lacks the boundary groups {missing}")
    x = domain.mesh.geometry.x
    comm = domain.comm
    got = (comm.allreduce(float(x[:, 0].min(initial=np.inf)), op=MPI.MIN),
           comm.allreduce(float(x[:, 0].max(initial=-np.inf)), op=MPI.MAX),
           comm.allreduce(float(x[:, 1].min(initial=np.inf)), op=MPI.MIN),
           comm.allreduce(float(x[:, 1].max(initial=-np.inf)), op=MPI.MAX))
    want = geom.bounds()
    if not np.allclose(got, want, rtol=0.0, atol=1e-6 * max(geom.D, geom.H)):
        raise InputError("--mesh", str(path), "spans x in [{:g}, {:g}], y in [{:g}, {:g}] mm, but the "
                         "geometry's model spans x in [{:g}, {:g}], y in [{:g}, {:g}] mm".format(*got, *want))
