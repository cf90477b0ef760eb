"""The rules of a phase-field run under damage control (`solver.damage_control`): a load step
that needs more than `solver.damage_control_after` staggered passes (a crack that runs at fixed
load) is undone, and the run goes on in path steps that each add a prescribed damage, with λ
an unknown that may fall (`solver.fem.pathfollow`). The path steps are tabled as the load steps
are. A run resumed from its checkpoint goes on under the control it was killed in; a mesh
refined where the crack went takes damage control up again only if the step it goes on from
was a path step. What the next path step depends on (the predictor's last state, the
increments) is checkpointed with each path step, so that a resumed run takes the same steps.
"""

import time

from ..cases import jcurve as jcurve_case
from ..fem.loading import StepStats
from ..fem.pathfollow import DamageControl
from .driver import Stop

#: under damage control a run ends once the force has fallen to this fraction of its peak
BROKEN_FORCE = 0.02


class DamageControlRules:
    path_since = None     # under damage control from: {"row", "stretch", "reason"}
    path = None           # the DamageControl of this mesh's path steps
    _path_meta = None     # a resumed checkpoint's DamageControl.state() meta ...
    _saved_path = {}      # ... and this rank's arrays of it (taken up in setup)

    def _switch_to_damage_control(self, err, progress):
        """Go on under damage control after `err` (an `Unstable` load step, undone)."""
        self.path_since = {"row": len(self.rows), "stretch": 1.0 + self.pf.current_load, "reason": err.reason}
        if progress:
            progress(f"λ = {1.0 + self.pf.current_load:.4f}: {err.reason}; going on under damage control")
        self._follow_path(progress, guess=err.target)

    def _follow_path(self, progress, guess=None):
        """Path steps of solver.damage_control each (`solver.fem.pathfollow`), tabled as the
        load steps are, until λ passes the last stretch, the layer has broken or a stop rule
        ends the run; at most solver.max_path_steps of them (status budget)."""
        pf, sv, fr = self.pf, self.cfg["solver"], self.cfg["fracture"]
        # a crack on a symmetry line of the model holds (2ε/3) of damage per unit length
        self.path = path = DamageControl(pf, sv["damage_control"] * 2.0 * fr["eps"] / 3.0,
                                         max_halvings=sv["max_cutbacks"])
        if self._path_meta is not None and self.resumed is not None:    # resumed on this mesh
            path.take_up(self._path_meta, self._saved_path)
        self._path_meta, self._saved_path = None, {}
        t_end = jcurve_case.stretches(self.cfg)[-1] - 1.0
        while pf.current_load < t_end - 1e-12:
            steps = len(self.rows) - self.path_since["row"]      # also those before a resume
            if steps >= sv["max_path_steps"]:
                raise Stop("budget", f"{steps} path steps under damage control (solver.max_path_steps) "
                                     f"done, at λ = {1.0 + pf.current_load:.5g}{self._refined()}")
            t0, halved = time.perf_counter(), path.stats["halvings"]
            k = path.step(guess)
            guess = None
            self._record(pf.current_load, StepStats(pf.current_load, k, path.stats["halvings"] - halved,
                                                    time.perf_counter() - t0), progress)
            self._stop_if_broken()

    def _stop_if_broken(self):
        """Under damage control: end the run once the force has fallen to BROKEN_FORCE of its
        peak (the layer has broken through)."""
        from .phasefield import force_peak      # (that module imports this one)

        peak, last = force_peak(self.rows), self.rows[-1]
        if peak["force"] > 0 and last["force"] <= BROKEN_FORCE * peak["force"]:
            raise Stop("ok", f"the layer has broken: at λ = {last['stretch']:.5g} the force is "
                             f"{last['force']:.4g} {self.force_unit}, {last['force'] / peak['force']:.1%} of "
                             f"its peak {peak['force']:.5g} {self.force_unit} at λ = {peak['stretch']:.5g}"
                             f"{self._refined()}")

    def resume_state(self):
        meta = {**super().resume_state(), "path": self.path_since}
        if self.path is not None:
            meta["path_control"] = self.path.state()[0]
        return meta

    def restore_state(self, meta):
        super().restore_state(meta)
        self.path_since, self._path_meta = meta.get("path"), meta.get("path_control")

    def _checkpoint(self, load, state):
        extra = {} if self.path is None else self.path.state()[1]
        super()._checkpoint(load, {**state, **extra})

    def _refine_where_damaged(self, stop, progress):
        self.path = None        # its predictor's states are of the old mesh
        super()._refine_where_damaged(stop, progress)
        if self.path_since is not None and len(self.rows) <= self.path_since["row"]:
            self.path_since = None      # the new mesh goes on from a load-controlled step
