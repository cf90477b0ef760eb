"""A J-curve case: its keys with their defaults, its validation (InputError naming the dotted
key, the value and the allowed range) and the objects it describes (geometry, material, λ
grid). Pure Python: no FE library is imported here.
"""

import numpy as np

from ..errors import InputError
from ..fem.jdomains import DEFAULT_DOMAINS, check_domains
from ..layer.geometry import LayerGeometry
from ..physics.materials import LAW_PARAMETERS, make_material
from .checks import MAX_LENGTH, MAX_MODULUS, MAX_NU, MAX_STRETCH, MIN_MODULUS, check_number, is_number, merge, prefixed

#: every key a jcurve case may have, with its default (None: optional / rule-based)
JCURVE_DEFAULTS = {
    "geometry": {"D": 10.0, "H": 1.0, "crack": "cross", "a": 0.1, "d": None,
                 "h_tip": 0.0025, "h_max": None, "r_tip": None, "grading": 0.3,
                 "h_corner": None},
    "material": {"law": "neo-hookean", "mu": 1.0, "nu": 0.4995, **dict.fromkeys(LAW_PARAMETERS)},
    "formulation": "mixed",
    "stretches": {"stop": 1.5, "num": 40, "values": None},
    "j_domains": [list(d) for d in DEFAULT_DOMAINS],
    "solver": {"rtol": 1e-10, "atol": 1e-10, "max_iterations": 25, "max_cutbacks": 8,
               "quadrature_degree": None, "time_limit": 3600.0,
               "tip_mesh_retries": 2},
    "output": {"fields": False},
}

def resolve_jcurve(given, check_j=True):
    """Full jcurve case from a partial mapping; raises InputError on any bad key or value.
    check_j: also check that the J-integral domains fit the tip mesh."""
    cfg = merge(JCURVE_DEFAULTS, given or {}, "")
    for p in ("geometry.D", "geometry.H", "geometry.a", "geometry.h_tip"):
        check_number(cfg, p, positive=True, high=MAX_LENGTH, why="mm")
    check_number(cfg, "geometry.grading", positive=True, high=10.0, why="size growth per mm")
    for p in ("geometry.d", "geometry.h_max", "geometry.r_tip", "geometry.h_corner"):
        check_number(cfg, p, positive=p != "geometry.r_tip", optional=True, low=0.0, high=MAX_LENGTH,
                     why="mm")
    check_number(cfg, "material.mu", positive=True, low=MIN_MODULUS, high=MAX_MODULUS,
                 why="MPa; elastomers have 0.01-100 MPa")
    check_number(cfg, "material.nu", low=-0.999999, high=MAX_NU,
                 why="Poisson's ratio; closer to 1/2, κ/μ = 2ν/(1 − 2ν) exceeds 5e5")
    check_number(cfg, "material.alpha", positive=True, optional=True, high=50.0,
                 why="the strain-stiffening exponent")   # the laws check their own parameters too
    check_number(cfg, "solver.rtol", positive=True, high=0.1, why="relative Newton tolerance")
    check_number(cfg, "solver.atol", positive=True, high=0.1, why="Newton tolerance relative to "
                 "the problem's first residual")
    check_number(cfg, "solver.max_iterations", integer=True, low=1, high=1000)
    check_number(cfg, "solver.max_cutbacks", integer=True, low=0, high=50,
                 why="successive step halvings; the step never falls below 1e-5")
    check_number(cfg, "solver.quadrature_degree", integer=True, optional=True, low=1, high=12)
    check_number(cfg, "solver.time_limit", positive=True, optional=True)
    check_number(cfg, "solver.tip_mesh_retries", integer=True, low=0, high=5,
                 why="solves again on a finer tip mesh when the tip mesh has a limit point")
    if cfg["formulation"] not in ("mixed", "p1", "p2"):
        raise InputError("formulation", cfg["formulation"], "one of mixed, p1, p2")
    if not isinstance(cfg["output"]["fields"], bool):
        raise InputError("output.fields", cfg["output"]["fields"], "true or false")
    doms = cfg["j_domains"]
    if (not isinstance(doms, list) or len(doms) < 1
            or not all(isinstance(d, (list, tuple)) and len(d) == 2 and all(map(is_number, d))
                       and 0 < d[0] < d[1] < 1 for d in doms)):
        raise InputError("j_domains", doms, "a list of [R_in, R_out] fractions of the tip's admissible "
                         "radius with 0 < R_in < R_out < 1")
    stretches(cfg)   # validates
    geom = geometry(cfg)
    prefixed("geometry", geom.validate)
    if check_j:
        prefixed("geometry", check_domains, geom.tips(), doms, geom.h_tip)
    material(cfg)
    return cfg


def stretches(cfg):
    """The λ grid: `values` if given, else `num` equal steps from 1 to `stop`."""
    s = cfg["stretches"]
    if s.get("values") is not None:
        vals = s["values"]
        if not isinstance(vals, list) or not vals or not all(map(is_number, vals)):
            raise InputError("stretches.values", vals, "a non-empty list of finite numbers")
        vals = [float(v) for v in vals]
        key = "stretches.values"
    else:
        stop, num = s["stop"], s["num"]
        if not isinstance(num, int) or isinstance(num, bool) or not 1 <= num <= 100_000:
            raise InputError("stretches.num", num, "a positive integer (at most 100000)")
        if not is_number(stop) or not 1.0 < stop <= MAX_STRETCH:
            raise InputError("stretches.stop", stop, f"1 < λ_stop <= {MAX_STRETCH:g} (a finite "
                             "stretch in tension)")
        vals = list(1.0 + (float(stop) - 1.0) * np.arange(1, num + 1) / num)
        key = "stretches.stop"
    if min(vals) < 1.0:
        raise InputError(key, min(vals), "the J-curve supports λ >= 1 (tension) only")
    if max(vals) > MAX_STRETCH:
        raise InputError(key, max(vals), f"λ <= {MAX_STRETCH:g}: the layer's elements fold long before")
    if any(b <= a for a, b in zip(vals, vals[1:])):
        raise InputError("stretches.values", vals, "must increase strictly")
    return vals


def geometry(cfg):
    return LayerGeometry(**cfg["geometry"])


def material(cfg):
    m = cfg["material"]
    return prefixed("material", lambda: make_material(m["law"], m["mu"], m["nu"],
                                                      **{k: m[k] for k in LAW_PARAMETERS}))
