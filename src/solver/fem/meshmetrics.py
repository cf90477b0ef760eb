"""Distances and edge lengths on a triangle mesh (numpy): how far points are from segments,
how long each triangle's longest edge is. Units: mm."""

import numpy as np


def distance_to_segments(points, segments):
    """Distance (mm) of each of the points (n, 2) to the nearest of the segments
    [(x0, y0, x1, y1, ...)] (extra entries, e.g. a path's h, are ignored)."""
    X = np.asarray(points)[:, :2]
    d = np.full(len(X), np.inf)
    for x0, y0, x1, y1, *_ in segments:
        p0, v = np.array([x0, y0]), np.array([x1 - x0, y1 - y0])
        s = np.clip(((X - p0) @ v) / max(v @ v, 1e-30), 0.0, 1.0)
        d = np.minimum(d, np.linalg.norm(X - p0 - s[:, None] * v, axis=1))
    return d


def longest_edges(points, cells):
    """Longest edge (mm) of each triangle; points (n, 2 or 3), cells (m, 3) rows into points."""
    P = np.asarray(points)[:, :2][np.asarray(cells)]
    return np.max([np.linalg.norm(P[:, i] - P[:, j], axis=1) for i, j in ((0, 1), (1, 2), (2, 0))], axis=0)


def components(n, edges):
    """Connected-component labels (n,) of the graph with n nodes and the edges (k, 2) (node
    index pairs): each node gets the smallest node index of its component."""
    label = np.arange(n)
    edges = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
    while True:
        new = label.copy()
        low = np.minimum(label[edges[:, 0]], label[edges[:, 1]])
        np.minimum.at(new, edges[:, 0], low)
        np.minimum.at(new, edges[:, 1], low)
        new = new[new]                         # pointer jumping: log-many rounds on a path
        if np.array_equal(new, label):
            return label
        label = new


def connected_to(points, edges, seeds):
    """Which of the points (n, 2) are connected through the edges (k, 2) to a seed point
    (boolean mask (n,) seeds): a broken zone's parts that hang together with the pre-crack."""
    label = components(len(points), edges)
    return np.isin(label, label[np.asarray(seeds, dtype=bool)])
