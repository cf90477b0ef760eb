# Default study. Every default is stated here; units mm, MPa, N/mm.
# Issue 2 (core) builds the J-curves behind the paper's Fig. 3(b, c); the other figures come with
# the pipeline issue.

# Fidelity picks mesh and step sizes for every case: smoke (CI, seconds), quick (default),
# paper (finer tips and λ steps; see benchmarks/README.md for the error and the cost of each).
fidelity: quick
fidelities:
  smoke: {h_tip: 0.005, num: 6}
  quick: {h_tip: 0.0025, num: 40}
  paper: {h_tip: 0.00125, num: 80}

# J-curve studies: `base` is a jcurve case (see README: "Case files"), `grid` lists the values
# of dotted keys to sweep (every combination is one case).
jcurves:
  fig3:
    base:
      geometry: {D: 10.0, H: 1.0, crack: cross, a: 0.1}
      material: {law: neo-hookean, mu: 1.0}
      stretches: {stop: 1.3}
    grid:
      material.nu: [0.25, 0.45, 0.4995]
