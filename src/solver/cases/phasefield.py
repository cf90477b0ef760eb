"""A phase-field case: its keys with their defaults (those of a J-curve case's geometry and
material plus the fracture, stop and staggered-solver keys), its validation (InputError
naming the dotted key) and the layer geometry refined along the crack paths that its mesh is
made from. Pure Python: no FE library is imported here.
"""

import copy

from ..errors import InputError
from ..layer.cracks import CRACKS
from ..layer.geometry import LayerGeometry
from ..physics.fracture import MATCHED, VOLUMETRIC
from ..physics.nucleation import NUCLEATION, Strength
from ..fem.staggered import StaggeredOptions
from . import checks
from .jcurve import JCURVE_DEFAULTS, resolve_jcurve

PHASEFIELD_DEFAULTS = {
    "geometry": dict(JCURVE_DEFAULTS["geometry"], path_length=None, refine=None,
                     precrack="geometric"),
    "material": dict(JCURVE_DEFAULTS["material"]),
    "formulation": "mixed",
    "kinematics": "plane-strain",
    "fracture": {"Gc": 0.1, "sigma_ts": 1.0, "sigma_hs": 2.0, "sigma_cs": None, "eps": 0.02,
                 "h_over_eps": 0.2, "eta": 1e-2, "eta_kappa": None, "irreversibility": "strict",
                 "volumetric": "all", "sigma_hs_scatter": None, "nucleation": "drucker-prager"},
    "stretches": {"stop": 1.2, "num": 40, "values": None},
    "stop": {"arm_growth": None, "force_drop": None},
    "solver": {"tol_z": 1e-4, "max_passes": 200, "acceleration": "anderson", "max_cutbacks": 8,
               "switch": "lagged", "max_newton": 50, "time_limit": 14400.0, "max_total_passes": None,
               "hold_broken": True, "refine_passes": 2, "refine_below": 0.05, "monolithic_after": None, "linesearch": "l2",
               "predictor": "none", "reuse_jacobian": True, "u_rtol_passes": None,
               "pass_newton": None, "damage_control": None, "damage_control_after": 30,
               "max_path_steps": 400},
    "output": {"fields": True, "picture": True},
}
KINEMATICS = ("plane-strain", "axisymmetric")
# the u Newton's line search: l2 (secant on |F|²), cp (a zero of the step's directional
# derivative: the energy's critical point along the step), bt (backtracking on |F|)
LINESEARCHES = ("l2", "cp", "bt")
# where the u Newton starts at a new load: none (the last converged u, Newton's first step the
# tangent predictor) or secant (extrapolated from the last two steps; phasefield.md)
PREDICTORS = ("none", "secant")
# geometric: the crack is a cut of the mesh (a released symmetry line in the quarter model);
# band: an uncut mesh with the crack as an initial phase field z = 0 on the crack line (the
# optimal AT1 profile 1 − (1 − d/2ε)² around it), held by irreversibility;
# profiled: the cut with that profile around it, i.e. a crack whose tip damage zone has already
# formed (a clean cut must first build it, a barrier of 0.05–0.1 G_c in the Drucker–Prager
# model and 0.4 G_c in classical AT1: benchmarks/griffith_onset.py)
PRECRACKS = ("geometric", "band", "profiled")
# h/ε above this does not resolve the crack's profile (about 1/3)
MAX_H_OVER_EPS = 1.0 / 3.0 + 1e-9


def _one_of(key, value, allowed):
    if not isinstance(value, str) or value not in allowed:
        raise InputError(key, value, f"one of {', '.join(allowed)}")


def resolve_phasefield(given):
    """Full phase-field case; InputError names any bad key or value."""
    cfg = checks.merge(PHASEFIELD_DEFAULTS, given or {}, "")
    fr, sv, g = cfg["fracture"], cfg["solver"], cfg["geometry"]
    checks.check_number(cfg, "fracture.Gc", positive=True, high=1.0e4, why="N/mm")
    checks.check_number(cfg, "fracture.eps", positive=True, high=checks.MAX_LENGTH, why="mm")
    checks.check_number(cfg, "fracture.h_over_eps", positive=True, low=0.01, high=MAX_H_OVER_EPS,
                        why="the element size on the crack paths must resolve ε; 1/5 recommended")
    checks.check_number(cfg, "fracture.eta", positive=True, high=0.5, why="residual stiffness")
    if isinstance(fr["eta_kappa"], str):
        if fr["eta_kappa"] != MATCHED:
            raise InputError("fracture.eta_kappa", fr["eta_kappa"],
                             f"a number in (0, 0.5], null (= eta) or {MATCHED} (eta·μ/κ)")
    else:
        checks.check_number(cfg, "fracture.eta_kappa", positive=True, optional=True, high=0.5,
                            why="residual bulk stiffness")
    checks.check_number(cfg, "fracture.sigma_ts", positive=True, high=checks.MAX_MODULUS, why="MPa")
    for key in ("sigma_hs", "sigma_cs"):
        checks.check_number(cfg, f"fracture.{key}", positive=True, optional=True,
                            high=checks.MAX_MODULUS, why="MPa")
    checks.check_number(cfg, "solver.tol_z", positive=True, high=0.5, why="largest change of z")
    sc = fr["sigma_hs_scatter"]
    if sc is not None:
        if not isinstance(sc, dict) or set(sc) - {"amplitude", "patch", "seed"}:
            raise InputError("fracture.sigma_hs_scatter", sc, "a mapping {amplitude, patch (mm), seed}")
        sc = fr["sigma_hs_scatter"] = {"amplitude": 0.1, "patch": 0.1, "seed": 0, **sc}
        if not (checks.is_number(sc["amplitude"]) and 0 <= sc["amplitude"] < 1):
            raise InputError("fracture.sigma_hs_scatter.amplitude", sc["amplitude"], "in [0, 1)")
        if not (checks.is_number(sc["patch"]) and 0 < sc["patch"] <= checks.MAX_LENGTH):
            raise InputError("fracture.sigma_hs_scatter.patch", sc["patch"], "a patch size > 0 (mm)")
        if not isinstance(sc["seed"], int) or isinstance(sc["seed"], bool) or not 0 <= sc["seed"] < 2 ** 63:
            raise InputError("fracture.sigma_hs_scatter.seed", sc["seed"], "an integer >= 0")
    for key, high in (("max_passes", 100_000), ("max_newton", 1000), ("max_cutbacks", 50)):
        checks.check_number(cfg, f"solver.{key}", positive=True, integer=True, high=high)
    checks.check_number(cfg, "solver.time_limit", positive=True, optional=True)
    checks.check_number(cfg, "solver.max_total_passes", positive=True, integer=True, optional=True)
    checks.check_number(cfg, "solver.monolithic_after", positive=True, integer=True, optional=True,
                        high=100_000, why="staggered passes of a step before the coupled Newton")
    checks.check_number(cfg, "solver.u_rtol_passes", positive=True, optional=True, high=0.1,
                        why="relative |F| tolerance of the u Newton while z still changes by much")
    checks.check_number(cfg, "solver.pass_newton", positive=True, integer=True, optional=True,
                        high=1000, why="u Newton iterations after a z update before it is halved")
    checks.check_number(cfg, "solver.damage_control", positive=True, optional=True, high=checks.MAX_LENGTH,
                        why="the damage added per path step, as the length (mm) of a crack on a "
                            "symmetry line that holds it: ∫(z_n − z) dΩ = (2ε/3) × this")
    checks.check_number(cfg, "solver.damage_control_after", positive=True, integer=True, high=100_000,
                        why="staggered passes of a load step before the run goes on under damage control")
    checks.check_number(cfg, "solver.max_path_steps", positive=True, integer=True, high=1_000_000,
                        why="path steps under damage control before the run ends (status budget)")
    if sv["damage_control"] is not None and sv["damage_control_after"] >= sv["max_passes"]:
        raise InputError("solver.damage_control_after", sv["damage_control_after"],
                         f"below solver.max_passes = {sv['max_passes']}, or a load step fails before "
                         "the run goes on under damage control")
    checks.check_number(cfg, "solver.refine_passes", integer=True, low=0, high=5,
                        why="solves again from λ = 1, refined where the crack left the mesh")
    checks.check_number(cfg, "solver.refine_below", low=0.05, high=0.999,
                        why="z below which damage in a cell longer than ε/2 is not resolved: the run "
                            "goes on on a mesh refined there")
    for key, value in (("solver.hold_broken", sv["hold_broken"]), ("solver.reuse_jacobian", sv["reuse_jacobian"]),
                       ("output.fields", cfg["output"]["fields"]), ("output.picture", cfg["output"]["picture"])):
        if not isinstance(value, bool):
            raise InputError(key, value, "true or false")
    _one_of("fracture.nucleation", fr["nucleation"], tuple(NUCLEATION))
    _one_of("solver.linesearch", sv["linesearch"], LINESEARCHES)
    _one_of("solver.predictor", sv["predictor"], PREDICTORS)
    if fr["nucleation"] == "none" and fr["sigma_hs_scatter"] is not None:
        raise InputError("fracture.sigma_hs_scatter", fr["sigma_hs_scatter"],
                         "a strength scatter needs nucleation: drucker-prager")
    checks.prefixed("fracture", Strength.from_values, fr["sigma_ts"], fr["sigma_hs"], fr["sigma_cs"])
    checks.check_number(cfg, "geometry.a", positive=True, high=checks.MAX_LENGTH, why="mm")
    if g["crack"] != "none" and not fr["eps"] < g["a"]:
        raise InputError("fracture.eps", fr["eps"], f"ε must be below the arm length a = {g['a']:g} mm "
                         "so that the pre-crack grows by Griffith")
    jc = copy.deepcopy({k: v for k, v in cfg.items() if k in ("geometry", "material", "formulation", "stretches")})
    for key in ("path_length", "refine", "precrack"):
        jc["geometry"].pop(key)
    jc["geometry"]["h_tip"] = h = fr["h_over_eps"] * fr["eps"]
    try:                                  # geometry, material and λ checks, first
        resolve_jcurve(jc, check_j=False)
    except InputError as err:
        if err.key != "geometry.h_tip":
            raise
        # the tip size of a phase-field mesh is h = (h/ε)·ε, set through the fracture keys
        raise InputError("fracture.eps", fr["eps"], f"the element size h = h/ε · ε = {h:g} mm on the "
                         f"crack paths: {err.allowed}") from None
    crack = CRACKS[g["crack"]]
    _one_of("kinematics", cfg["kinematics"], KINEMATICS)
    if cfg["kinematics"] == "axisymmetric" and not crack.axisymmetric:
        raise InputError("geometry.crack", g["crack"], "axisymmetric layers (x = r) take a crack "
                         f"with no arm on the axis ({', '.join(n for n, c in CRACKS.items() if c.axisymmetric)}); "
                         "a vertical arm would lie on the axis")
    if g["refine"] is not None and not isinstance(g["refine"], list):
        raise InputError("geometry.refine", g["refine"], "a list of segments [x0, y0, x1, y1] in mm")
    for seg in g["refine"] or ():
        if not (isinstance(seg, (list, tuple)) and len(seg) == 4 and all(map(checks.is_number, seg))):
            raise InputError("geometry.refine", seg, "segments [x0, y0, x1, y1] in mm")
    _one_of("geometry.precrack", g["precrack"], PRECRACKS)
    if g["precrack"] != "geometric" and not crack.band:
        raise InputError("geometry.precrack", g["precrack"], f"an initial z = 0 band is for the "
                         f"quarter-model cracks {', '.join(n for n, c in CRACKS.items() if c.band)}, "
                         f"not {g['crack']!r}")
    if g["crack"] == "none" and not g["refine"]:
        raise InputError("geometry.refine", None, "a layer without pre-crack needs the segments "
                         "where cracks may nucleate, [[x0, y0, x1, y1], ...] in mm, refined to h")
    checks.check_number(cfg, "geometry.path_length", positive=True, optional=True, high=checks.MAX_LENGTH)
    checks.check_number(cfg, "stop.arm_growth", positive=True, optional=True, high=checks.MAX_LENGTH)
    checks.check_number(cfg, "stop.force_drop", positive=True, optional=True, high=0.99,
                        why="the fraction of the peak force by which the force must fall")
    growth, L = cfg["stop"]["arm_growth"], g["path_length"]
    if growth is not None and L is not None and L < growth + 2.0 * fr["eps"]:
        raise InputError("geometry.path_length", L, f"the refined path must reach past the arm "
                         f"growth the run waits for: at least stop.arm_growth + 2ε = "
                         f"{growth + 2.0 * fr['eps']:g} mm")
    checks.prefixed("solver", lambda: StaggeredOptions(acceleration=sv["acceleration"], switch=sv["switch"]))
    checks.prefixed("fracture", lambda: StaggeredOptions(irreversibility=fr["irreversibility"]))
    _one_of("fracture.volumetric", fr["volumetric"], VOLUMETRIC)
    checks.prefixed("geometry", layer_geometry(cfg).validate)   # the refined paths fit; the mesh is not too large
    return cfg


def crack_segments(cfg):
    """The pre-crack arms [(x0, y0, x1, y1)] of the model, mm (from the crossing point)."""
    g = cfg["geometry"]
    return CRACKS[g["crack"]].segments(LayerGeometry(**{k: g[k] for k in ("D", "H", "crack", "a", "d")}))


def default_path_length(cfg):
    """Length of the refined growth paths beyond each tip, mm: 2a, or longer when the run is
    to stop at an arm growth: that growth plus 5ε, so that the damage zone ahead of the broken
    tip stays on the mesh that resolves ε until the run stops."""
    growth = cfg["stop"]["arm_growth"]
    return max(2.0 * cfg["geometry"]["a"], (growth or 0.0) + 5.0 * cfg["fracture"]["eps"])


def layer_geometry(cfg):
    """The layer geometry refined to h = (h/ε)·ε along both possible growth paths (and, for a
    band or profiled pre-crack, along the crack lines too)."""
    g = dict(cfg["geometry"])
    fr = cfg["fracture"]
    h = fr["h_over_eps"] * fr["eps"]
    L = g.pop("path_length") or default_path_length(cfg)
    extra = g.pop("refine") or ()
    precrack = g.pop("precrack")
    base = LayerGeometry(**{**g, "h_tip": h})
    paths = []
    for tip in base.tips():
        (x, y), (tx, ty) = tip.point, tip.direction
        _, xmax, ymin, ymax = base.bounds()
        x1 = min(max(x + L * tx, 0.0), xmax)
        y1 = min(max(y + L * ty, ymin + h), ymax - h)
        paths.append((x, y, x1, y1, h))
    paths += [(*map(float, seg), h) for seg in extra]
    if precrack != "geometric":       # the initial phase field needs h along the crack lines
        paths = [(*seg, h) for seg in crack_segments(cfg)] + paths
    if precrack == "band":
        g["crack"] = "none"
    return LayerGeometry(**{**g, "h_tip": h, "refine_paths": tuple(paths)})


