"""Refine paths that cover where damage went: the segments a phase-field run adds to its
geometry when its crack has left the mesh that resolves ε, so that the next mesh resolves ε
there too. Pure numpy; lengths in mm.

The damaged points are binned on a square grid of spacing b = r/2 (r: the plateau half-width
of a refine path of size h, within which the mesh has size h), every occupied bin and its
eight neighbours are marked, and the marked bins are joined into segments through their
centres, row by row or column by column, whichever needs fewer. A point within r/2 + r − b/√2
≈ 1.15 r of a damaged point then lies in a plateau: the damage zone (2ε wide on each side of
a crack) and the first stretch of its way on are resolved.
"""

import numpy as np

from ..fem.meshmetrics import distance_to_segments

#: more segments than this make gmsh's size field slow (one Threshold field per segment) and
#: mean that the damage is not a crack but a region; the run says so instead
MAX_SEGMENTS = 400


def _runs(keys):
    """Runs of consecutive integers in the sorted array `keys`: [(first, last), ...]."""
    if keys.size == 0:
        return []
    breaks = np.flatnonzero(np.diff(keys) > 1)
    starts = np.r_[keys[0], keys[breaks + 1]]
    ends = np.r_[keys[breaks], keys[-1]]
    return list(zip(starts.tolist(), ends.tolist()))


def cell_points(triangles, spacing):
    """Points (m, 2) filling the `triangles` (n, 3, 2: vertex coordinates, mm) at most
    `spacing` apart (mm): a damaged coarse cell is damaged all over, not at its vertices."""
    p = np.asarray(triangles, dtype=float).reshape(-1, 3, 2)
    if p.size == 0:
        return np.zeros((0, 2))
    edge = np.linalg.norm(p - np.roll(p, -1, axis=1), axis=2).max(axis=1)
    divisions = np.maximum(1, np.ceil(edge / spacing)).astype(int)
    out = []
    for n in np.unique(divisions):
        i, j = np.array([(i, j) for i in range(n + 1) for j in range(n + 1 - i)]).T / n
        w = np.stack([1.0 - i - j, i, j], axis=1)                         # barycentric (q, 3)
        out.append(np.einsum("qv,cvd->cqd", w, p[divisions == n]).reshape(-1, 2))
    return np.concatenate(out)


def damage_paths(points, h, plateau, bounds):
    """Refine paths ((x0, y0, x1, y1, h), ...) covering the damaged `points` (n, 2) with the
    mesh size h (mm). plateau: the half-width of a path's h plateau (mm); bounds: (xmin, xmax,
    ymin, ymax) of the model, mm (the segments are clipped to it). Empty when there are no
    points; ValueError if more than MAX_SEGMENTS are needed."""
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    if points.size == 0:
        return ()
    b = 0.5 * plateau
    cells = np.unique(np.floor(points / b).astype(np.int64), axis=0)
    marked = np.unique((cells[:, None, :] + np.array([(i, j) for i in (-1, 0, 1) for j in (-1, 0, 1)])[None])
                       .reshape(-1, 2), axis=0)
    xmin, xmax, ymin, ymax = bounds

    def centre(i, j):
        return (min(max((i + 0.5) * b, xmin), xmax), min(max((j + 0.5) * b, ymin), ymax))

    best = None
    for along in (0, 1):               # rows (runs along x), then columns (runs along y)
        across = 1 - along
        segs = []
        for k in np.unique(marked[:, across]):
            line = np.sort(marked[marked[:, across] == k, along])
            for first, last in _runs(line):
                ij0, ij1 = [0, 0], [0, 0]
                ij0[along], ij1[along], ij0[across], ij1[across] = first, last, k, k
                segs.append((*centre(*ij0), *centre(*ij1), h))
        if best is None or len(segs) < len(best):
            best = segs
    if len(best) > MAX_SEGMENTS:
        raise ValueError(f"the damage spreads over {len(marked)} bins of {b:.3g} mm, which needs "
                         f"{len(best)} refine segments (at most {MAX_SEGMENTS}): a damaged region, "
                         f"not a crack")
    return tuple(dict.fromkeys(best))  # distinct, in order


def path_sizes(geom, paths, points):
    """The element size (mm) that the refine `paths` ((x0, y0, x1, y1, h), ...) of the layer
    geometry `geom` ask the mesh for at `points` (n, 2), by the law of `solver.layer.geometry`
    that gmsh's Threshold fields implement: h within r = `geom.plateau(h)` of the segment,
    growing by `grading` per mm beyond, at most h_coarse (also where no path is near). What a
    mesh is designed to have there, free of the scatter of a triangulation's actual cells."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    size = np.full(len(pts), geom.h_coarse)
    for path in paths:
        h = float(path[4])
        d = distance_to_segments(pts, [path])
        size = np.minimum(size, h + geom.grading * np.maximum(0.0, d - geom.plateau(h)))
    return size


def design_sizes(geom, points):
    """The element size (mm) that the mesh of `geom` is built for at `points` (n, 2): the
    `path_sizes` of its refine paths, its plate corners and its crack tips together."""
    tips = tuple((*t.point, *t.point, geom.h_tip) for t in geom.tips())
    return path_sizes(geom, tuple(geom.refine_paths) + geom.corner_paths() + tips, points)
