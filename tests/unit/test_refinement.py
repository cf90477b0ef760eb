"""The refine paths a phase-field run adds where damage went: they cover the damaged points
and a margin around them with the h plateau, in few segments, and say when the damage is a
region rather than a crack."""

import numpy as np
import pytest

from solver.layer.refinement import MAX_SEGMENTS, cell_points, damage_paths


def _distance(points, paths):
    """Distance (mm) of each point (n, 2) to the nearest path segment."""
    best = np.full(len(points), np.inf)
    for x0, y0, x1, y1, _ in paths:
        a, d = np.array([x0, y0]), np.array([x1 - x0, y1 - y0])
        t = np.clip(((points - a) @ d) / max(d @ d, 1e-300), 0.0, 1.0)
        best = np.minimum(best, np.linalg.norm(points - a - t[:, None] * d, axis=1))
    return best


@pytest.mark.parametrize("angle", [0.0, 90.0, 30.0])
def test_a_crack_and_a_margin_around_it_lie_in_the_plateau(angle):
    """A straight crack of 1 mm at any angle: every point within 1.1 × the plateau half-width
    of it is inside some path's plateau (the margin the module docstring states: 1.15), and a
    horizontal or vertical crack takes 3 segments (its marked bins in three rows or columns)."""
    h, plateau, bounds = 0.0066, 0.066, (-5.0, 5.0, -5.0, 5.0)
    s = np.linspace(0.0, 1.0, 400)
    c, sn = np.cos(np.radians(angle)), np.sin(np.radians(angle))
    crack = np.c_[0.1 + s * c, 0.2 + s * sn]
    paths = damage_paths(crack, h, plateau, bounds)
    assert all(p[4] == h for p in paths)
    rng = np.random.default_rng(0)
    around = crack[rng.integers(0, len(crack), 4000)] + rng.uniform(-1, 1, (4000, 2)) * 1.1 * plateau / np.sqrt(2)
    assert _distance(around, paths).max() <= plateau
    if angle in (0.0, 90.0):
        assert len(paths) == 3
    else:
        assert len(paths) < 100


def test_paths_are_clipped_to_the_model_and_empty_without_damage():
    """Damage on the symmetry line y = 0 of a quarter model (x, y >= 0): no path leaves it."""
    bounds = (0.0, 5.0, 0.0, 0.5)
    paths = damage_paths(np.c_[np.linspace(4.9, 5.0, 20), np.zeros(20)], 0.0066, 0.066, bounds)
    xy = np.array([p[:4] for p in paths])
    assert xy[:, [0, 2]].min() >= 0.0 and xy[:, [0, 2]].max() <= 5.0
    assert xy[:, [1, 3]].min() >= 0.0 and xy[:, [1, 3]].max() <= 0.5
    assert damage_paths(np.zeros((0, 2)), 0.0066, 0.066, bounds) == ()


def test_damage_spread_over_a_region_is_refused_with_the_reason():
    rng = np.random.default_rng(1)
    points = rng.uniform(0.0, 10.0, (20000, 2))
    with pytest.raises(ValueError, match=f"at most {MAX_SEGMENTS}"):
        damage_paths(points, 0.0066, 0.066, (0.0, 10.0, 0.0, 10.0))


def test_cell_points_fill_a_coarse_triangle():
    """A damaged cell of 0.3 mm is sampled all over: every point of it lies within the spacing
    of a sample, and no sample lies outside it."""
    tri = np.array([[[0.0, 0.0], [0.3, 0.0], [0.1, 0.25]]])
    spacing = 0.02
    pts = cell_points(tri, spacing)
    rng = np.random.default_rng(2)
    w = rng.dirichlet(np.ones(3), 2000)
    inside = w @ tri[0]
    nearest = np.min(np.linalg.norm(inside[:, None, :] - pts[None], axis=2), axis=1)
    assert nearest.max() <= spacing
    a, b, c = tri[0]
    lam = np.linalg.solve(np.c_[b - a, c - a], (pts - a).T).T
    assert lam.min() >= -1e-12 and lam.sum(axis=1).max() <= 1 + 1e-12
    assert cell_points(np.zeros((0, 3, 2)), spacing).shape == (0, 2)


def test_components_split_a_broken_zone_into_what_hangs_together():
    """Two chains of points, one touching a seed: only that chain is attached to it; the
    pointer-jumping labels agree with a plain flood fill on a long path."""
    from solver.fem.meshmetrics import components, connected_to

    n = 500
    chain = np.c_[np.arange(n - 1), np.arange(1, n)]
    chain = chain[chain[:, 0] != 299]              # 0..299 and 300..499
    label = components(n, chain)
    assert (label[:300] == 0).all() and (label[300:] == 300).all()
    seeds = np.zeros(n, dtype=bool)
    seeds[450] = True
    attached = connected_to(np.zeros((n, 2)), chain, seeds)
    assert not attached[:300].any() and attached[300:].all()
    assert components(3, np.zeros((0, 2))).tolist() == [0, 1, 2]
