"""Tests of solver.geometry: physical groups, lengths, areas, tip refinement, the slit of the
half model, tips() and input validation. Meshes are coarse (h_tip = a/10) to stay fast."""

import math

import gmsh
import numpy as np
import pytest

from solver.errors import InputError
from solver.layer.cracks import CRACKS
from solver.layer.geometry import LayerGeometry
from solver.layer.mesh import PHYSICAL_TAGS, build_mesh

REL = 1e-9


def read_mesh(path):
    """Read a .msh back with gmsh: {"groups": {name: (dim, tag, elements (n,k) node tags)},
    "xy": {node tag: (x, y)}, "tri": (n,3) node tags of `layer`}."""
    gmsh.initialize(readConfigFiles=False)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.merge(str(path))
        tags, xyz, _ = gmsh.model.mesh.getNodes()
        xy = {int(t): tuple(c[:2]) for t, c in zip(tags, np.reshape(xyz, (-1, 3)))}
        groups = {}
        for dim, tag in gmsh.model.getPhysicalGroups():
            etype = {1: 1, 2: 2}[dim]   # 2-node lines, 3-node triangles
            elems = [np.reshape(gmsh.model.mesh.getElementsByType(etype, int(e))[1], (-1, dim + 1))
                     for e in gmsh.model.getEntitiesForPhysicalGroup(dim, tag)]
            groups[gmsh.model.getPhysicalName(dim, tag)] = (dim, tag, np.vstack(elems).astype(int))
    finally:
        gmsh.finalize()
    assert sorted(xy) == list(range(1, len(xy) + 1))   # contiguous tags (dolfinx needs them)
    return {"groups": groups, "xy": xy, "tri": groups["layer"][2]}


def length(mesh, name):
    xy = mesh["xy"]
    return sum(math.dist(xy[a], xy[b]) for a, b in mesh["groups"][name][2])


def area(mesh):
    xy = mesh["xy"]
    total = 0.0
    for a, b, c in mesh["tri"]:
        (xa, ya), (xb, yb), (xc, yc) = xy[a], xy[b], xy[c]
        total += 0.5 * ((xb - xa) * (yc - ya) - (xc - xa) * (yb - ya))   # signed: no flips
    return total


def edge_owners(tri):
    owners = {}
    for k, t in enumerate(tri):
        for i in range(3):
            owners.setdefault(frozenset((t[i], t[(i + 1) % 3])), []).append(k)
    return owners


def check_boundary_groups(mesh):
    """The dim-1 groups cover exactly the boundary edges of the triangulation (edges with one
    triangle), each once: facets are consistent with the (possibly cracked) triangles."""
    boundary = {e for e, own in edge_owners(mesh["tri"]).items() if len(own) == 1}
    tagged = [frozenset(map(int, line)) for dim, _, lines in mesh["groups"].values()
              if dim == 1 for line in lines]
    assert len(tagged) == len(set(tagged))
    assert set(tagged) == boundary


def n_components(tri):
    """Connected components of triangles through shared edges (union-find)."""
    parent = list(range(len(tri)))

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for own in edge_owners(tri).values():
        for k in own[1:]:
            parent[find(k)] = find(own[0])
    return len({find(i) for i in range(len(tri))})


@pytest.fixture(scope="module")
def quarter_cross(tmp_path_factory):
    geom = LayerGeometry(crack="cross", a=0.1, h_tip=0.01)
    path = tmp_path_factory.mktemp("mesh") / "cross.msh"
    stats = build_mesh(geom, path)
    return geom, stats, read_mesh(path), path


def test_quarter_cross_groups_lengths_area(quarter_cross):
    geom, _, mesh, path = quarter_cross
    names = {"sym_x", "sym_y", "crack_h", "crack_v", "top", "right", "layer"}
    assert set(mesh["groups"]) == names
    assert all(mesh["groups"][n][1] == PHYSICAL_TAGS[n] for n in names)
    D, H, a = geom.D, geom.H, geom.a
    expected = {"crack_h": a, "crack_v": a, "sym_y": D / 2 - a, "sym_x": H / 2 - a,
                "top": D / 2, "right": H / 2}
    for name, value in expected.items():
        assert length(mesh, name) == pytest.approx(value, rel=REL), name
    assert area(mesh) == pytest.approx(D * H / 4, rel=REL)
    assert path.read_text().split("\n")[1].split()[0] == "4.1"
    assert n_components(mesh["tri"]) == 1
    check_boundary_groups(mesh)


@pytest.mark.parametrize("crack, lengths", [
    ("horizontal", {"crack_h": 0.1, "sym_y": 4.9, "sym_x": 0.5}),
    ("vertical", {"crack_v": 0.1, "sym_y": 5.0, "sym_x": 0.4}),
    ("none", {"sym_y": 5.0, "sym_x": 0.5}),
])
def test_quarter_variants(tmp_path, crack, lengths):
    geom = LayerGeometry(crack=crack, a=0.1, h_tip=0.01)
    build_mesh(geom, tmp_path / "m.msh")
    mesh = read_mesh(tmp_path / "m.msh")
    assert set(mesh["groups"]) == set(lengths) | {"top", "right", "layer"}
    for name, value in lengths.items():
        assert length(mesh, name) == pytest.approx(value, rel=REL), name
    assert area(mesh) == pytest.approx(geom.D * geom.H / 4, rel=REL)
    check_boundary_groups(mesh)


def test_tip_size_and_graded_count(quarter_cross, tmp_path):
    geom, stats, _, _ = quarter_cross
    assert set(stats["h_tip_actual"]) == {"H", "V"}
    for h in stats["h_tip_actual"].values():
        assert 0.5 * geom.h_tip <= h <= 1.5 * geom.h_tip
    assert stats["h_max"] <= 1.5 * geom.h_coarse
    assert stats["h_min"] >= 0.3 * geom.h_tip
    finer = build_mesh(LayerGeometry(crack="cross", a=0.1, h_tip=0.005), tmp_path / "f.msh")
    assert max(finer["h_tip_actual"].values()) <= 1.5 * 0.005
    ratio = finer["n_triangles"] / stats["n_triangles"]
    assert 1.05 < ratio < 2.5


def test_refine_path(tmp_path):
    h = 0.01
    geom = LayerGeometry(crack="none", a=0.0, h_tip=0.01, refine_paths=((1.0, 0.1, 3.0, 0.3, h),))
    stats = build_mesh(geom, tmp_path / "p.msh")
    assert stats["n_triangles"] > 5 * build_mesh(LayerGeometry(crack="none", a=0.1, h_tip=0.01),
                                                 tmp_path / "n.msh")["n_triangles"]
    mesh = read_mesh(tmp_path / "p.msh")
    xy = mesh["xy"]
    for t in mesh["tri"]:
        cx, cy = np.mean([xy[n] for n in t], axis=0)
        if math.hypot(cx - 2.0, cy - 0.2) < 0.05:      # around the path midpoint
            assert max(math.dist(xy[t[i]], xy[t[i - 1]]) for i in range(3)) <= 1.5 * h


def test_cells_follow_the_size_law_of_the_paths(tmp_path):
    """`path_sizes` is the size gmsh's Threshold fields ask for: at increasing distance from
    a refine path (on the plateau and through the grading) the median longest edge of the
    triangles lies within 15 % of it (measured: 0-3 %; single cells scatter by 0.8-1.4)."""
    from solver.layer.refinement import path_sizes

    path = (1.0, 0.0, 3.0, 0.0, 0.01)
    geom = LayerGeometry(crack="none", a=0.0, h_tip=0.01, refine_paths=(path,))
    build_mesh(geom, tmp_path / "p.msh")
    mesh = read_mesh(tmp_path / "p.msh")
    P = np.array([[mesh["xy"][n] for n in t] for t in mesh["tri"]])
    centre = P.mean(axis=1)
    edge = np.max([np.linalg.norm(P[:, i] - P[:, i - 1], axis=1) for i in range(3)], axis=0)
    want = path_sizes(geom, [path], centre)
    seen = set()
    for y in (0.01, 0.04, 0.08, 0.12, 0.2, 0.3):
        near = (np.abs(centre[:, 0] - 2.0) < 0.3) & (np.abs(centre[:, 1] - y) < 0.01)
        assert near.any()
        ratio = np.median(edge[near] / want[near])
        assert 0.85 < ratio < 1.15, (y, ratio)
        seen.add(round(float(np.median(want[near])), 4))
    assert len(seen) == 4        # the plateau and three sizes of the grading were probed


@pytest.mark.parametrize("d, a, v_up", [(0.5, 0.1, True), (0.2, 0.1, True), (0.08, 0.1, False)])
def test_half_model_slit(tmp_path, d, a, v_up):
    geom = LayerGeometry(crack="cross-near-plate", a=a, d=d, h_tip=a / 10)
    stats = build_mesh(geom, tmp_path / "h.msh")
    mesh = read_mesh(tmp_path / "h.msh")
    names = {"sym_x", "crack_v", "crack_h_upper", "crack_h_lower", "top", "bottom", "right",
             "layer"}
    assert set(mesh["groups"]) == names
    assert set(stats["h_tip_actual"]) == ({"H", "V_up", "V_down"} if v_up else {"H", "V_down"})
    D, H, yc = geom.D, geom.H, geom.yc
    assert area(mesh) == pytest.approx(D * H / 2, rel=REL)
    crack_v = 2 * a if v_up else a
    for name, value in {"crack_h_upper": a, "crack_h_lower": a, "crack_v": crack_v,
                        "sym_x": H - crack_v, "top": D / 2, "bottom": D / 2, "right": H}.items():
        assert length(mesh, name) == pytest.approx(value, rel=REL), name

    xy, tri = mesh["xy"], mesh["tri"]
    owners = edge_owners(tri)
    faces = {}
    for name, side in (("crack_h_upper", 1), ("crack_h_lower", -1)):
        lines = mesh["groups"][name][2]
        faces[name] = {int(n) for n in lines.ravel()}
        for n1, n2 in lines:   # an open face: one triangle per edge, on its own side
            own = owners[frozenset((n1, n2))]
            assert len(own) == 1
            assert side * (np.mean([xy[n][1] for n in tri[own[0]]]) - yc) > 0
    upper, lower = faces["crack_h_upper"], faces["crack_h_lower"]
    shared = upper & lower
    assert len(shared) == 1 and xy[shared.pop()] == pytest.approx((a, yc), abs=1e-12)
    key = lambda n: (round(xy[n][0], 12), round(xy[n][1], 12))  # noqa: E731
    assert sorted(map(key, upper)) == sorted(map(key, lower))   # same coordinates
    assert all(abs(xy[n][1] - yc) < 1e-12 for n in upper | lower)
    # the crossing point (0, yc) is duplicated: two distinct nodes there
    assert sum(1 for n in xy if math.dist(xy[n], (0.0, yc)) < 1e-12) == 2
    assert n_components(tri) == 1
    check_boundary_groups(mesh)
    assert max(stats["h_tip_actual"].values()) <= 1.5 * geom.h_tip


def test_tips_quarter_cross():
    tips = {t.name: t for t in LayerGeometry(crack="cross", a=0.3, h_tip=0.01).tips()}
    assert set(tips) == {"H", "V"}
    H, V = tips["H"], tips["V"]
    assert H.point == (0.3, 0.0) and H.direction == (1.0, 0.0) and H.symmetry_factor == 2.0
    assert V.point == (0.0, 0.3) and V.direction == (0.0, 1.0) and V.symmetry_factor == 2.0
    assert H.r_max == pytest.approx(0.3)      # x = 0 at distance a
    assert V.r_max == pytest.approx(0.2)      # the plate at H/2 - a
    assert [t.name for t in LayerGeometry(crack="horizontal").tips()] == ["H"]
    assert [t.name for t in LayerGeometry(crack="vertical").tips()] == ["V"]
    assert LayerGeometry(crack="none").tips() == []
    assert LayerGeometry(crack="horizontal", D=0.5, a=0.2, h_tip=0.01).tips()[0].r_max == \
        pytest.approx(0.05)   # right edge at D/2 - a


def test_tips_half_model():
    geom = LayerGeometry(crack="cross-near-plate", a=0.15, d=0.2, h_tip=0.005)
    geom.validate()
    tips = {t.name: t for t in geom.tips()}
    assert set(tips) == {"H", "V_up", "V_down"}
    assert tips["H"].point == pytest.approx((0.15, 0.3)) and tips["H"].symmetry_factor == 1.0
    assert tips["H"].r_max == pytest.approx(0.15)
    assert tips["V_up"].point == pytest.approx((0.0, 0.45)) and tips["V_up"].direction == (0, 1)
    assert tips["V_up"].r_max == pytest.approx(0.05)           # plate at d - a
    assert tips["V_down"].point == pytest.approx((0.0, 0.15))
    assert tips["V_down"].direction == (0, -1) and tips["V_down"].symmetry_factor == 2.0
    assert tips["V_down"].r_max == pytest.approx(0.15)         # the slit at distance a
    near = LayerGeometry(crack="cross-near-plate", a=0.1, d=0.1, h_tip=0.005)
    assert [t.name for t in near.tips()] == ["H", "V_down"]    # upper arm would reach the plate
    assert near.tips()[0].r_max == pytest.approx(0.1)


@pytest.mark.parametrize("kwargs, text", [
    (dict(crack="cross", a=0.5), "invalid a = 0.5"),
    (dict(crack="vertical", a=0.6), "invalid a = 0.6"),
    (dict(crack="horizontal", a=5.0), "a < D/2"),
    (dict(crack="diagonal"), "invalid crack = 'diagonal'"),
    (dict(a=0.1, h_tip=0.03), "invalid h_tip = 0.03: 0 < h_tip <= a/4"),
    (dict(h_tip=0.0), "invalid h_tip = 0.0"),
    (dict(crack="cross", d=0.3), "invalid d = 0.3"),
    (dict(crack="cross-near-plate"), "invalid d = None"),
    (dict(crack="cross-near-plate", d=0.0), "invalid d = 0.0: 0 < d <= H/2"),
    (dict(crack="cross-near-plate", d=0.7), "invalid d = 0.7"),
    (dict(crack="cross-near-plate", d=0.01, h_tip=0.005), "invalid h_tip = 0.005"),  # H tip
    (dict(crack="cross", a=0.45, h_tip=0.01), "r_max"),     # V tip 0.05 from the plate
    (dict(h_max=0.001), "invalid h_max"),
    (dict(grading=0.0), "invalid grading"),
    (dict(D=-1.0), "invalid D"),
    (dict(refine_paths=((0.0, 0.0, 6.0, 0.0, 0.01),)), "invalid refine_paths"),
    (dict(refine_paths=((0.0, 0.0, 1.0),)), "invalid refine_paths"),
])
def test_bad_inputs(tmp_path, kwargs, text):
    geom = LayerGeometry(**kwargs)
    with pytest.raises(InputError, match=text.replace("(", r"\(")):
        geom.validate()
    with pytest.raises(InputError):
        build_mesh(geom, tmp_path / "x.msh")
    assert not (tmp_path / "x.msh").exists()


def test_crack_names():
    assert tuple(CRACKS) == ("cross", "horizontal", "vertical", "none", "cross-near-plate")
    assert LayerGeometry(crack="cross-near-plate", d=0.5).model == "half"
    assert {LayerGeometry(crack=c).model for c in tuple(CRACKS)[:4]} == {"quarter"}
