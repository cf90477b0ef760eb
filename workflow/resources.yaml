# Measured cost of one job of each rule, per fidelity: the largest max RSS (MB) and wall time
# (s) over the rule's jobs in the `benchmark:` files (results/benchmarks/<rule>/*.tsv) of a
# complete run of the default config.yaml at that fidelity (smoke: config/smoke.yaml). A cluster
# job asks for 2× the memory and 3× the time, at least 1000 MB and 10 min, doubled on a retry;
# a phase-field job at least its solver.time_limit plus 5 min (solver/cases/resources.py).
# Debian 12, 2 cores (one job per core); smoke 2026-12-18, quick and paper as noted. Rerun the
# workflow and update these numbers when a change makes jobs costlier:
#   .venv/bin/python -m solver.cases.resources results/benchmarks
measured:
  smoke:
    mesh: {max_rss_mb: 113, seconds: 1.0}
    jcurve: {max_rss_mb: 215, seconds: 4.2}
    phasefield: {max_rss_mb: 246, seconds: 13.8}
    figure: {max_rss_mb: 153, seconds: 2.8}
  quick:       # 2026-12-21, a slow day, the first 14 min beside a CI run (the Fig. 1(c) disc: 1 002 s)
    mesh: {max_rss_mb: 134, seconds: 3.1}
    jcurve: {max_rss_mb: 222, seconds: 106.7}
    phasefield: {max_rss_mb: 441, seconds: 1001.8}
    figure: {max_rss_mb: 202, seconds: 3.4}
  # paper: J-curves and the other phase-field runs from the paper-fidelity workflow of
  # 2026-12-20 (longest J-curve 129 s, Fig. 1(e) 1 204 s); the Fig. 1(c) disc that breaks was
  # still in its breaking step after 100 min (83 min of CPU, 2026-12-21, beside other runs):
  # 6 000 s is a lower bound, not a measurement. Meshes, figures and every RSS: the quick
  # numbers (not measured at this fidelity).
  paper:
    mesh: {max_rss_mb: 134, seconds: 3.1}
    jcurve: {max_rss_mb: 222, seconds: 129}
    phasefield: {max_rss_mb: 441, seconds: 6000}
    figure: {max_rss_mb: 202, seconds: 3.4}
