"""Studies: a base case and a grid of dotted keys → the list of resolved cases, each with a
readable `key=value` directory name. Used by the workflow; no FE work here."""

import copy
import itertools

from . import config as cfgmod
from .errors import InputError

#: short names for the directory path, in this order; other swept keys are appended as they are
PATH_KEYS = [("geometry.crack", "crack"), ("geometry.D", "D"), ("geometry.H", "H"),
             ("geometry.a", "a"), ("geometry.d", "d"), ("material.law", "law"),
             ("material.alpha", "alpha"), ("material.nu", "nu"), ("material.mu", "mu"),
             ("formulation", "form"), ("geometry.h_tip", "htip")]
MESH_KEYS = ["crack", "D", "H", "a", "d", "h_tip", "h_max", "r_tip", "grading", "h_corner"]


def set_dotted(case, key, value):
    node = case
    parts = key.split(".")
    for p in parts[:-1]:
        node = node.setdefault(p, {})
    node[parts[-1]] = value


def get_dotted(case, key):
    node = case
    for p in key.split("."):
        node = node[p]
    return node


def expand(study, fidelity, name="study"):
    """Resolved cases of one study {base, grid} at a fidelity {h_tip, num}."""
    base = copy.deepcopy(study.get("base", {}))
    base.setdefault("geometry", {}).setdefault("h_tip", fidelity["h_tip"])
    base.setdefault("stretches", {}).setdefault("num", fidelity["num"])
    grid = study.get("grid") or {}
    keys = list(grid)
    cases = []
    for values in itertools.product(*(grid[k] for k in keys)):
        case = copy.deepcopy(base)
        for k, v in zip(keys, values):
            set_dotted(case, k, v)
        try:
            cases.append(cfgmod.resolve_jcurve(case))
        except InputError as err:
            raise InputError(f"jcurves.{name}: {err.key}", err.value, err.allowed) from None
    return cases


def _fmt(v):
    return f"{v:g}" if isinstance(v, float) else str(v)


def case_path(case):
    """Readable directory name: crack=cross/D=10/H=1/a=0.1/law=neo-hookean/nu=0.4995/..."""
    parts = []
    for key, short in PATH_KEYS:
        v = get_dotted(case, key)
        if v is not None:
            parts.append(f"{short}={_fmt(v)}")
    parts.append(f"lam={_fmt(case['stretches']['stop'])}x{case['stretches']['num']}"
                 if case["stretches"]["values"] is None else f"lam={len(case['stretches']['values'])}pts")
    return "/".join(parts)


def mesh_path(case):
    """Meshes depend on geometry only: one per distinct geometry, shared by material sweeps."""
    g = case["geometry"]
    return "_".join(f"{k}={_fmt(g[k])}" for k in MESH_KEYS if g.get(k) is not None)
