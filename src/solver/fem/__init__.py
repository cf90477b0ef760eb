"""The finite-element solvers on dolfinx: mixed u–p hyperelasticity (`elasticity`), the
J-integral (`jintegral`, its q-domains in `jdomains`), the staggered phase-field solver
(`phasefield`, its options in `staggered`, `anderson`; its damage-controlled path steps in
`pathfollow`), the load stepping they share
(`loading`, `assembly`), the det F > 0 check of Newton's states (`admissibility`), what a
failed ramp's last state looks like (`diagnosis`), meshes with named groups (`domain`,
`meshmetrics`), boundary conditions (`conditions`), and `compat`, the one place that knows
dolfinx 0.5 from 0.9.
`conditions`, `jdomains`, `meshmetrics` and `staggered` are pure Python; the others need dolfinx.
`elasticity` and `phasefield` are longer than the other modules: each is one solver class whose
parts (forms, PETSc callbacks, stepping, outputs) share its state."""
