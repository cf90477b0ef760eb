"""How the staggered phase-field solver iterates (pure data, checked on construction)."""

import dataclasses
from dataclasses import dataclass

from ..errors import InputError

IRREVERSIBILITY = ("strict", "threshold")
ACCELERATIONS = ("anderson", "none")
SWITCHES = ("implicit", "lagged")


@dataclass(frozen=True)
class StaggeredOptions:
    """How the staggered solver iterates (not what it solves).

    irreversibility: "strict" (z ≤ z of the last step) or "threshold" (only where z ≤ 0.05);
    tol_z: a step has converged when max|Δz| of a pass < tol_z; max_passes per step;
    acceleration: "anderson" (depth `anderson_depth`) or "none"; switch: the compression switch
    of c_e "implicit" or "lagged" (cell-wise fixed in the passes, updated between at most
    `max_switch_rounds` rounds); max_z_halvings: how often a z update that u cannot follow is
    halved; hold_broken: see `solver.fem.phasefield`; max_growth: a step whose broken zone grows by
    more (mm) fails and is cut back (None: no limit); monolithic_after: after this many passes
    of a step without convergence, and as many passes after each success, the coupled Newton
    (`solver.fem.monolithic`) is tried from the current iterate; after a failure the wait
    doubles (None: never); u_rtol_passes: the u Newton's relative tolerance in the passes that
    follow a pass which changed z by 10 tol_z or more (None: the full tolerance in every pass).
    A step converges only on a pass whose u was solved to the full tolerance, so the fixed
    point and its test are those of exact passes; the loose passes only get there sooner;
    pass_newton: the u Newton iterations after a z update before that update is halved (the
    last halving gets the full budget; None: the full budget, max_newton, every time);
    damage_control_after: a load step that needs more passes raises `Unstable` (its state
    restored), so that the caller goes on under damage control (`solver.fem.pathfollow`;
    None: never)."""

    irreversibility: str = "strict"
    tol_z: float = 1e-4
    max_passes: int = 200
    acceleration: str = "anderson"
    anderson_depth: int = 5
    switch: str = "implicit"
    max_switch_rounds: int = 3
    max_z_halvings: int = 6
    hold_broken: bool = True
    max_growth: float = None
    monolithic_after: int = None
    u_rtol_passes: float = None
    pass_newton: int = None
    damage_control_after: int = None

    def __post_init__(self):
        for key, allowed in (("irreversibility", IRREVERSIBILITY), ("acceleration", ACCELERATIONS),
                             ("switch", SWITCHES)):
            if getattr(self, key) not in allowed:
                raise InputError(key, getattr(self, key), f"one of {', '.join(allowed)}")

    @classmethod
    def split(cls, options):
        """(StaggeredOptions of the keys of `options` that are its fields, the other keys)."""
        names = {f.name for f in dataclasses.fields(cls)}
        return (cls(**{k: v for k, v in options.items() if k in names}),
                {k: v for k, v in options.items() if k not in names})
