"""The layer's geometry and mesh controls (`LayerGeometry`), its validation and a size
estimate of its mesh, before anything is meshed. Pure Python; lengths in mm. The crack
configurations (which model, tips, boundary, conditions) are the registry `solver.layer.cracks`;
`solver.layer.mesh` meshes a geometry with gmsh.

Mesh size law (all lengths mm): around every crack tip the size is `h_tip` up to the distance
`r_tip` and then grows linearly, by `grading` mm of element size per mm of distance, until it
reaches `h_max`:  h(r) = min(h_max, h_tip + grading * max(0, r - r_tip)).  Each refine path
(segment) gets the same law with its own size h and plateau half-width r_tip * h / h_tip.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import InputError
from .cracks import Tip, configuration

J_MIN_ELEMENTS = 6   # a J-integral domain needs r_max >= 6 h_tip around each tip
R_TIP_FACTOR = 10.0  # default plateau radius r_tip = 10 h_tip
# Meshes estimated above this many triangles are refused before gmsh runs: a direct (MUMPS)
# solve of the P2/P1 problem on them needs more memory than a compute node has (about 20 M
# unknowns), and gmsh itself would run for hours.
MAX_CELLS = 4_000_000
# a tip mesh finer than a/10⁴ changes G by nothing measurable (G converges about linearly
# in h_tip: 0.1 % at a/80) and leaves the tip elements at the round-off of the coordinates
MIN_H_TIP_OVER_A = 1.0e-4


@dataclass(frozen=True)
class LayerGeometry:
    """Layer dimensions, crack configuration and mesh controls (all lengths in mm)."""

    D: float = 10.0          # width, mm
    H: float = 1.0           # thickness, mm
    crack: str = "cross"
    a: float = 0.1           # arm length, mm
    d: float | None = None   # cross-near-plate only: crossing point to top plate, mm
    h_tip: float = 0.0025    # element size at tips, mm (a/40 for the default a)
    h_max: float | None = None   # coarse size, mm (None -> min(H/4, D/20))
    r_tip: float | None = None   # radius of the h_tip plateau, mm (None -> 10 h_tip)
    grading: float = 0.3     # size growth per unit distance beyond r_tip (dimensionless)
    refine_paths: tuple = ()  # ((x0, y0, x1, y1, h), ...) segments refined to size h, mm
    h_corner: float | None = None  # size at the plate corners (x = D/2, y = ±H/2), mm
                                   # (None -> H/100): the bonded corners are stress
                                   # singularities that pollute G when left coarse

    # -- derived quantities -------------------------------------------------------------
    @property
    def config(self):
        """The crack configuration's registry entry (`solver.layer.cracks`)."""
        return configuration(self.crack)

    @property
    def model(self) -> str:
        """"quarter" (cracks on the symmetry lines) or "half" (x >= 0, real slit)."""
        return self.config.model

    @property
    def yc(self) -> float:
        """y of the crossing point, mm (0 in the quarter model)."""
        return self.config.crossing(self)[1]

    @property
    def h_coarse(self) -> float:
        """Coarse element size actually used, mm."""
        return self.h_max if self.h_max is not None else min(self.H / 4, self.D / 20)

    @property
    def r_plateau(self) -> float:
        """Radius of the h_tip plateau actually used, mm."""
        return self.r_tip if self.r_tip is not None else R_TIP_FACTOR * self.h_tip

    def plateau(self, h) -> float:
        """Half-width (mm) of the plateau of a refine path of size h: r_plateau scaled by h/h_tip."""
        return self.r_plateau * h / self.h_tip

    def corner_paths(self) -> tuple:
        """Point-like refine paths at the plate corners of the model (x = D/2, y = ±H/2)."""
        h = self.h_corner if self.h_corner is not None else self.H / 100
        h = min(max(h, self.h_tip), self.h_coarse)
        ys = (self.H / 2, -self.H / 2) if self.model == "half" else (self.H / 2,)
        return tuple((self.D / 2, y, self.D / 2, y, h) for y in ys)

    def estimated_cells(self) -> dict:
        """Upper estimate of the triangle count, by what refines it: {"background", "tips",
        "paths", "corners"}. Each refined feature (a tip point, a path segment of length L)
        fills the band at distance r with perimeter 2L + 2πr with triangles of area
        (√3/4) h(r)², h(r) the size law of the module docstring; overlaps count twice."""
        c, g, hc = math.sqrt(3.0) / 4.0, self.grading, self.h_coarse
        x0, x1, y0, y1 = self.bounds()
        area, diag = (x1 - x0) * (y1 - y0), math.hypot(x1 - x0, y1 - y0)

        def feature(L, h, r0):
            R = min(r0 + max(hc - h, 0.0) / g, diag)   # beyond R the size is h_coarse
            rp = min(r0, R)
            n = (2.0 * L * rp + math.pi * rp ** 2) / (c * h ** 2)
            if R > r0:
                ue = h + g * (R - r0)
                n += ((2.0 * L + 2.0 * math.pi * r0 - 2.0 * math.pi * h / g) * (1.0 / h - 1.0 / ue)
                      + 2.0 * math.pi / g * math.log(ue / h)) / (c * g)
            return min(n, area / (c * h ** 2))

        def path(p):
            x0_, y0_, x1_, y1_, h = (float(v) for v in p)
            return feature(math.hypot(x1_ - x0_, y1_ - y0_), h, self.plateau(h))

        return {"background": area / (c * hc ** 2),
                "tips": sum(feature(0.0, self.h_tip, self.r_plateau) for _ in self.tips()),
                "paths": sum(map(path, self.refine_paths)),
                "corners": sum(map(path, self.corner_paths()))}

    def boundary_groups(self) -> set:
        """Names of the boundary groups (dim 1) that the mesh of this geometry has."""
        names = {name for _, name in self.config.boundary(self)}
        return names | ({"crack_h_upper", "crack_h_lower"} if self.config.slit else set())

    def bounds(self) -> tuple:
        """(xmin, xmax, ymin, ymax) of the meshed model, mm."""
        return self.config.bounds(self)

    def tips(self) -> list[Tip]:
        """Crack tips of the meshed model (see `Tip` for names and conventions)."""
        return self.config.tips(self)

    def segments(self) -> list:
        """The pre-crack arms [(x0, y0, x1, y1)] in the model, mm."""
        return self.config.segments(self)

    def conditions(self) -> list:
        """The layer's Dirichlet conditions for load t = λ − 1 (`solver.fem.conditions`)."""
        return self.config.conditions(self)

    # -- validation -----------------------------------------------------------------------
    def validate(self) -> None:
        """Raise InputError (naming the parameter and its allowed range) if the geometry
        cannot give a valid mesh: D, H > 0; crack in CRACKS; 0 < a < D/2 (and a < H/2 with a
        vertical arm in the quarter model; a is ignored for 'none'); d given only for
        cross-near-plate, 0 < d <= H/2 and a < H - d; 0 < h_tip <= a/4; h_max >= h_tip;
        r_tip >= 0; grading > 0; r_max >= 6 h_tip for every tip; refine paths inside the
        model with 0 < h <= h_max."""
        _positive("D", self.D)
        _positive("H", self.H)
        config = configuration(self.crack)
        cracked = self.crack != "none"   # `a` (and h_tip <= a/4) is irrelevant without crack
        if cracked:
            _positive("a", self.a)
            if self.a >= self.D / 2:
                raise InputError("a", self.a, f"0 < a < D/2 = {self.D / 2:g} mm")
        config.validate(self)
        _positive("h_tip", self.h_tip)
        if cracked and self.h_tip > self.a / 4:
            raise InputError("h_tip", self.h_tip, f"0 < h_tip <= a/4 = {self.a / 4:g} mm")
        if self.h_max is not None:
            _number("h_max", self.h_max)
        if self.h_coarse < self.h_tip:
            raise InputError("h_max", self.h_coarse, f"h_max >= h_tip = {self.h_tip:g} mm")
        if self.r_tip is not None:
            _number("r_tip", self.r_tip)
            if self.r_tip < 0:
                raise InputError("r_tip", self.r_tip, "r_tip >= 0 mm (or None)")
        _positive("grading", self.grading)
        if self.h_corner is not None:
            _positive("h_corner", self.h_corner)
        if cracked and self.h_tip < MIN_H_TIP_OVER_A * self.a:
            raise InputError("h_tip", self.h_tip, f"h_tip >= a/10^4 = {MIN_H_TIP_OVER_A * self.a:g} mm: a "
                             "finer tip mesh changes G by nothing measurable and leaves the tip "
                             "elements at the round-off of the coordinates")
        for tip in self.tips():
            if tip.r_max < J_MIN_ELEMENTS * self.h_tip:
                raise InputError(
                    "h_tip", self.h_tip,
                    f"h_tip <= r_max/{J_MIN_ELEMENTS} = {tip.r_max / J_MIN_ELEMENTS:g} mm for "
                    f"tip {tip.name} (r_max = {tip.r_max:g} mm is its distance to the nearest "
                    "other boundary, set by a, d, H, D): reduce h_tip or change a/d")
        self._validate_paths()
        self._validate_size()

    def _validate_size(self) -> None:
        """Refuse a mesh too large to solve (MAX_CELLS), naming what makes it large."""
        parts = self.estimated_cells()
        total = sum(parts.values())
        if not total <= MAX_CELLS:
            big = max(parts, key=parts.get)
            key, value, hint = {
                "background": ("h_max", self.h_coarse, "raise h_max or shrink D, H"),
                "tips": ("h_tip", self.h_tip, "raise h_tip or reduce r_tip"),
                "paths": ("refine_paths", "(h along the paths)", "raise h on the refined paths "
                          "(phase field: fracture.h_over_eps or fracture.eps) or shorten them"),
                "corners": ("h_corner", self.h_corner, "raise h_corner"),
            }[big]
            raise InputError(key, value, f"the mesh would have about {total:.3g} triangles, more than "
                             f"the {MAX_CELLS:.0e} a direct solve fits in memory; {hint}")

    def _validate_paths(self) -> None:
        xmin, xmax, ymin, ymax = self.bounds()
        tol = 1e-12 * max(self.D, self.H)
        for path in self.refine_paths:
            try:
                x0, y0, x1, y1, h = (float(v) for v in path)
            except (TypeError, ValueError):
                raise InputError("refine_paths", path, "items (x0, y0, x1, y1, h), mm") from None
            for x, y in ((x0, y0), (x1, y1)):
                if not (xmin - tol <= x <= xmax + tol and ymin - tol <= y <= ymax + tol):
                    raise InputError("refine_paths", path,
                                     f"endpoints inside the model x in [{xmin:g}, {xmax:g}], "
                                     f"y in [{ymin:g}, {ymax:g}] mm")
            if not 0 < h <= self.h_coarse:
                raise InputError("refine_paths", path,
                                 f"path size 0 < h <= h_max = {self.h_coarse:g} mm")


def _number(key, value):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise InputError(key, value, "a finite number")


def _positive(key, value):
    _number(key, value)
    if value <= 0:
        raise InputError(key, value, "> 0")


