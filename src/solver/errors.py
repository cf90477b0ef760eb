"""Exceptions of the solver package.

`InputError` is raised for parameters that cannot make a valid problem; its message names the
parameter, the bad value and the allowed range, so that the CLI can print it as it is.
`SolveError` is raised when a nonlinear solve fails for good (after cut-backs); it carries the
reason and the last converged load so that callers can record the failure as data.
`Limit` (a SolveError) is raised when a run has used up a bound it was given, and is not
retried with a smaller step: `TimeLimit` (wall time, status "timeout") and `PassLimit` (a
number of staggered passes, status "budget": a bound that does not depend on the machine).
`Unstable` (a Limit) tells a run that asked for it that a load step needs more staggered
passes than it allows: the crack runs at fixed load, and the run goes on under damage control.
"""


class InputError(ValueError):
    """A parameter is out of its allowed range or unknown."""

    def __init__(self, key, value, allowed):
        self.key, self.value, self.allowed = key, value, allowed
        super().__init__(f"invalid {key} = {value!r}: {allowed}")


class SolveError(RuntimeError):
    """A load step failed for good; `reason` says why, `last_load` is the last converged load,
    `evidence` what the last converged state looks like (`solver.fem.diagnosis.Evidence`) when
    the solver examined it."""

    def __init__(self, reason, last_load=None, evidence=None):
        self.reason, self.last_load, self.evidence = reason, last_load, evidence
        super().__init__(f"solve failed: {reason} (last converged load: {last_load})")


class Limit(SolveError):
    """A bound of the run was reached; not retried with a smaller step. `status` is what the
    run records."""
    status = "limit"


class TimeLimit(Limit):
    """The run's wall-time limit was reached."""
    status = "timeout"


class PassLimit(Limit):
    """The run's budget of staggered passes (all steps and attempts together) is used up."""
    status = "budget"


class Unstable(Limit):
    """A load step took more staggered passes than the solver's `damage_control_after`
    (its state restored); `target` is the load it was aiming at."""
    status = "unstable"

    def __init__(self, reason, last_load=None, target=None):
        super().__init__(reason, last_load)
        self.target = target
