"""Case parameters: defaults, validation with messages naming the bad key, and the objects
(geometry, material) they describe. One case = one YAML mapping (or a dict)."""

import copy

import numpy as np

from .errors import InputError
from .jintegral import DEFAULT_DOMAINS, check_domains

#: every key a jcurve case may have, with its default (None: optional / rule-based)
JCURVE_DEFAULTS = {
    "geometry": {"D": 10.0, "H": 1.0, "crack": "cross", "a": 0.1, "d": None,
                 "h_tip": 0.0025, "h_max": None, "r_tip": None, "grading": 0.3,
                 "h_corner": None},
    "material": {"law": "neo-hookean", "mu": 1.0, "nu": 0.4995, "alpha": None},
    "formulation": "mixed",
    "stretches": {"stop": 1.5, "num": 40, "values": None},
    "j_domains": [list(d) for d in DEFAULT_DOMAINS],
    "solver": {"rtol": 1e-10, "atol": 1e-10, "max_iterations": 25, "max_cutbacks": 8,
               "quadrature_degree": None, "time_limit": 3600.0},
    "output": {"fields": False},
}


def merge(defaults, given, path):
    if not isinstance(given, dict):
        raise InputError(path or "case", given, "must be a mapping of keys to values")
    out = copy.deepcopy(defaults)
    for key, value in given.items():
        where = f"{path}.{key}" if path else key
        if key not in defaults:
            raise InputError(where, value, f"unknown key; allowed keys here: {sorted(defaults)}")
        if isinstance(defaults[key], dict):
            out[key] = merge(defaults[key], value if value is not None else {}, where)
        else:
            out[key] = value
    return out


def check_number(cfg, path, positive=False, integer=False, optional=False):
    section, key = path.split(".")
    v = cfg[section][key]
    if v is None and optional:
        return
    ok = isinstance(v, (int, float)) and not isinstance(v, bool) and np.isfinite(v)
    if integer:
        ok = ok and float(v).is_integer()
    if not ok or (positive and v <= 0):
        raise InputError(path, v, ("a positive " if positive else "a ") + ("integer" if integer else "number"))


def resolve_jcurve(given, check_j=True):
    """Full jcurve case from a partial mapping; raises InputError on any bad key or value.
    check_j: also check that the J-integral domains fit the tip mesh."""
    cfg = merge(JCURVE_DEFAULTS, given or {}, "")
    for p in ("geometry.D", "geometry.H", "geometry.a", "geometry.h_tip", "geometry.grading",
              "material.mu", "solver.rtol", "solver.atol"):
        check_number(cfg, p, positive=True)
    for p in ("geometry.d", "geometry.h_max", "geometry.r_tip", "geometry.h_corner", "material.alpha"):
        check_number(cfg, p, positive=True, optional=True)
    check_number(cfg, "material.nu")
    for p in ("solver.max_iterations", "solver.max_cutbacks"):
        check_number(cfg, p, integer=True)
    check_number(cfg, "solver.quadrature_degree", positive=True, integer=True, optional=True)
    check_number(cfg, "solver.time_limit", positive=True, optional=True)
    if cfg["formulation"] not in ("mixed", "p1", "p2"):
        raise InputError("formulation", cfg["formulation"], "must be one of mixed, p1, p2")
    doms = cfg["j_domains"]
    if (not isinstance(doms, list) or len(doms) < 1
            or not all(isinstance(d, (list, tuple)) and len(d) == 2 and 0 < d[0] < d[1] < 1 for d in doms)):
        raise InputError("j_domains", doms, "a list of [R_in, R_out] fractions of the tip's admissible "
                         "radius with 0 < R_in < R_out < 1")
    stretches(cfg)   # validates
    geom = geometry(cfg)
    geom.validate()
    if check_j:
        check_domains(geom.tips(), doms, geom.h_tip)
    material(cfg)
    return cfg


def stretches(cfg):
    """The λ grid: `values` if given, else `num` equal steps from 1 to `stop`."""
    s = cfg["stretches"]
    if s.get("values") is not None:
        vals = s["values"]
        if (not isinstance(vals, list) or not vals
                or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in vals)):
            raise InputError("stretches.values", vals, "a non-empty list of numbers")
        vals = [float(v) for v in vals]
    else:
        stop, num = s["stop"], s["num"]
        if not isinstance(num, int) or isinstance(num, bool) or num < 1:
            raise InputError("stretches.num", num, "a positive integer")
        if not isinstance(stop, (int, float)) or not stop > 1.0:
            raise InputError("stretches.stop", stop, "λ_stop must be > 1 (the J-curve is for tension)")
        vals = list(1.0 + (float(stop) - 1.0) * np.arange(1, num + 1) / num)
    if min(vals) < 1.0:
        raise InputError("stretches", min(vals), "the J-curve supports λ >= 1 (tension) only")
    if any(b <= a for a, b in zip(vals, vals[1:])):
        raise InputError("stretches.values", vals, "must increase strictly")
    return vals


def geometry(cfg):
    from .geometry import LayerGeometry

    g = dict(cfg["geometry"])
    return LayerGeometry(**g)


def material(cfg):
    from .materials import make_material

    m = cfg["material"]
    return make_material(m["law"], mu=m["mu"], nu=m["nu"], alpha=m["alpha"])
