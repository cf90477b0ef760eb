# Default study: every figure of Dahal & Kumar (2025) and the failure-mode map.
#   .venv/bin/snakemake -j2            all figures into results/figures/ (PNG, PDF, CSV)
#   .venv/bin/snakemake -j2 fig3       only what Fig. 3 needs
# Units: mm, MPa, N/mm (N for the axisymmetric disc). Every default is stated here or in the
# solver's case defaults (docs/cases.md).
#
# Assumptions the paper does not state (docs/workflow.md, "Assumed parameters"): μ = 1 MPa and G_c/μ
# sets G_c; strengths σ_ts = 1 MPa, σ_hs = 2 MPa and ε = 0.02 mm for the cross-crack runs of
# Figs. 2, 3, 5; the Fig. 1(c) silicone is that of Kamarei et al. (2024) as a neo-Hookean
# solid; the Fig. 1(e) natural rubber has μ = 0.59 MPa (Gent & Lindley 1959) with assumed
# G_c, strengths and a 10 mm × 2 mm layer (D/H = 5).

# Fidelity picks mesh and step sizes of every case that does not set them itself:
#   h_tip, num       J-curves: tip element size (mm) and number of λ steps
#   h_over_eps       phase field: element size on the crack paths / ε
#   pf_num           phase field: number of λ steps (cut back automatically where cracks grow)
# smoke: CI, minutes; quick: the default (docs/workflow.md: errors and cost); paper: finer.
fidelity: quick
fidelities:
  smoke: {h_tip: 0.005, num: 6, h_over_eps: 0.333, pf_num: 6}
  quick: {h_tip: 0.0025, num: 40, h_over_eps: 0.33, pf_num: 40}
  paper: {h_tip: 0.00125, num: 80, h_over_eps: 0.2, pf_num: 120}

# Per phase-field job: MPI ranks (counted as cores by the scheduler) and the MPI launcher
# ("srun" inside a Slurm allocation). On a cluster (profiles/slurm, docs/cluster.md): the
# partition and account to submit to (null: SBATCH_PARTITION / SBATCH_ACCOUNT, else the
# cluster's default); memory and run time per job come from workflow/resources.yaml.
resources: {phasefield_ranks: 1, mpirun: mpirun, partition: null, account: null}

# J-curve studies: `base` is a jcurve case, `grid` the values of dotted keys to sweep (every
# combination is one case), `cases` a list of single cases. Identical cases are run once.
jcurves:
  # ν × D/H at D = 10 mm: Figs. 3, 4(a), 5 and the failure-mode map draw from this grid
  layer:
    base:
      geometry: {D: 10.0, crack: cross, a: 0.1}
      material: {law: neo-hookean, mu: 1.0}
      stretches: {stop: 2.0}
    grid:
      material.nu: [0.25, 0.4, 0.45, 0.49, 0.4995]
      geometry.H: [2.0, 1.0, 0.5]
  fig3:
    base: &cross10
      geometry: {D: 10.0, H: 1.0, crack: cross, a: 0.1}
      material: {law: neo-hookean, mu: 1.0}
      stretches: {stop: 2.0}
    grid:
      material.nu: [0.25, 0.45, 0.4995]
  fig4_neo_hookean:
    base: &nh4995
      geometry: {D: 10.0, crack: cross, a: 0.1}
      material: {law: neo-hookean, mu: 1.0, nu: 0.4995}
      stretches: {stop: 2.0}
    grid: &aspects
      geometry.H: [2.0, 1.0, 0.5]
  fig4_power_law:
    base:
      geometry: {D: 10.0, crack: cross, a: 0.1}
      material: {law: power-law-i1, alpha: 4.0, mu: 1.0, nu: 0.4995}
      stretches: {stop: 2.0}
    grid: *aspects
  fig4_position:
    base:
      geometry: {D: 10.0, H: 2.0, a: 0.1}
      material: {law: neo-hookean, mu: 1.0, nu: 0.4995}
      stretches: {stop: 2.0}
    # The near-plate cross crack's quick tip mesh (h_tip = 0.0025 mm) has a limit point of its
    # own near λ = 1.42: the run solves it again on 0.002 mm, which reaches λ = 2
    # (docs/robustness.md, "Tip meshes with a limit point of their own").
    cases:
      - {geometry.crack: cross}
      - {geometry.crack: cross-near-plate, geometry.d: 0.1}
  fig5:
    base:
      geometry: {D: 10.0, crack: cross, a: 0.1}
      material: {law: neo-hookean, mu: 1.0, nu: 0.45}
      stretches: {stop: 2.0}
    grid:
      geometry.H: [1.0, 0.5]
  # Fig. 6: horizontal-only and vertical-only cracks of length a, from a/H = 0.01 to 0.45 of
  # the layer (a < H/2 = 0.5 mm for the vertical crack). The q-domains of the shortest cracks
  # need a tip mesh finer than the fidelity's: h_tip = a/20 for a <= 0.02 mm.
  fig6:
    base:
      geometry: {D: 10.0, H: 1.0}
      material: {law: neo-hookean, mu: 1.0, nu: 0.4995}
      stretches: {stop: 1.1}
    grid:
      geometry.crack: [horizontal, vertical]
    cases:
      - {geometry.a: 0.01, geometry.h_tip: 0.0005}
      - {geometry.a: 0.02, geometry.h_tip: 0.001}
      - {geometry.a: 0.05}
      - {geometry.a: 0.1}
      - {geometry.a: 0.15}
      - {geometry.a: 0.2}
      - {geometry.a: 0.3}
      - {geometry.a: 0.4}
      - {geometry.a: 0.45}

# Phase-field studies (cases of `solver phasefield`). A run stops once an arm has grown by
# stop.arm_growth (what its figure needs; also within a step whose crack then runs on past the
# refined mesh) or when its budget of staggered passes (solver.max_total_passes, all steps,
# attempts and meshes) is used up, recorded as status "budget". A crack that leaves the mesh
# that resolves ε makes the run go on on a mesh refined where it went (docs/cases.md).
# No wall-time limit (time_limit: null): what a figure shows must not depend on how busy the
# machine was. The quick runs use at most ~700 passes.
phasefield:
  fig3:
    base: &pf
      geometry: {D: 10.0, H: 1.0, crack: cross, a: 0.1}
      material: {law: neo-hookean, mu: 1.0}
      fracture: &pf_fracture {Gc: 0.1, sigma_ts: 1.0, sigma_hs: 2.0, eps: 0.02}
      stop: {arm_growth: 0.1}
      solver: {time_limit: null, max_total_passes: 5000}
      output: {fields: true, picture: true}
    cases:
      - {material.nu: 0.25, stretches.stop: 1.4}
      - {material.nu: 0.45, stretches.stop: 1.25}
      - {material.nu: 0.4995, stretches.stop: 1.06}
  # Fig. 2(b): the cross crack at ν = 0.4995 (the same case as in fig3: run once)
  fig2_cross:
    base:
      <<: *pf
      material: {law: neo-hookean, mu: 1.0, nu: 0.4995}
      stretches: {stop: 1.06}
  # Fig. 2(c, d): horizontal-only and vertical-only initial cracks, run on past the peak force.
  # The bulk term is degraded only in tension (broken material keeps κ in compression): the
  # vertical crack then reaches 2a 10 % faster (63 s instead of 70 s) with the same growth and
  # the force within 0.24 % (benchmarks/README.md, "arm_growth_2a.py")
  fig2:
    base:
      <<: *pf
      material: {law: neo-hookean, mu: 1.0, nu: 0.4995}
      fracture: {<<: *pf_fracture, volumetric: tension}
      stretches: {stop: 1.1}
      stop: {arm_growth: 0.2}
      solver: {time_limit: null, max_total_passes: 5000}
    grid:
      geometry.crack: [horizontal, vertical]
  # Fig. 5: ν = 0.45, D/H = 10 and 20, G_c/μ = 0.01, 0.1, 1 mm
  fig5:
    base:
      <<: *pf
      material: {law: neo-hookean, mu: 1.0, nu: 0.45}
    grid:
      geometry.H: [1.0, 0.5]
    cases:
      - {fracture.Gc: 0.01, stretches.stop: 1.1}
      - {fracture.Gc: 0.1, stretches.stop: 1.25}
      - {fracture.Gc: 1.0, stretches.stop: 1.5}
  # Fig. 1(c): poker chip without pre-crack as an axisymmetric disc, D/H = 10, the material of
  # the cross-crack runs. Broken material keeps η = 3e-3 of its shear stiffness and the matched
  # bulk one (η_κ = ημ/κ): with the default η_κ = η = 0.01 it keeps a bulk modulus of about 10μ,
  # and the disc damages as a diffuse zone instead of breaking. The centre is resolved over
  # r ≤ 0.6 mm and the whole thickness (lines 0.1 mm apart, whose h plateaus overlap), because
  # where through the thickness the crack forms is not known beforehand; the run stops once the
  # crack is 0.3 mm across. (The Kamarei et al. silicone disc, 25 mm × 0.625 mm, reaches
  # nucleation at λ ≈ 1.028 and its staggered passes then do not finish the step within
  # 600 s: docs/findings.md.)
  fig1c:
    base:
      kinematics: axisymmetric
      geometry: {crack: none, D: 10.0, H: 1.0,
                 refine: [[0.0, 0.0, 2.0, 0.0], [0.0, 0.0, 0.0, 0.45], [0.0, 0.1, 0.6, 0.1],
                          [0.0, 0.2, 0.6, 0.2], [0.0, 0.3, 0.6, 0.3], [0.0, 0.4, 0.6, 0.4]]}
      material: {law: neo-hookean, mu: 1.0, nu: 0.4995}
      fracture: {Gc: 0.1, sigma_ts: 1.0, sigma_hs: 2.0, eps: 0.02, eta: 3.0e-3, eta_kappa: matched}
      stretches: {stop: 1.05}
      stop: {arm_growth: 0.3}
      solver: {time_limit: null, max_total_passes: 5000, max_passes: 600}
  # Fig. 1(e): natural rubber, D/H = 5, no pre-crack, plane strain. σ_hs = 1.5 MPa is Gent's
  # cavitation pressure 5μ/2 (Gent & Lindley 1959); σ_ts = 2 MPa is assumed (Drucker–Prager
  # needs σ_ts < 3σ_hs). With σ_ts = 1, σ_hs = 2 MPa the free-edge corner at the plate breaks
  # first instead (docs/findings.md). Refined: the axis and a line beside it (the
  # crack widens to 0.08 mm), the mid-plane and a line just below the plate, over the central
  # 1.5 mm where the pressure is highest.
  fig1e:
    base:
      geometry: {crack: none, D: 10.0, H: 2.0,
                 refine: [[0.0, 0.0, 0.0, 0.98], [0.12, 0.4, 0.12, 0.98], [0.0, 0.0, 1.5, 0.0],
                          [0.0, 0.97, 1.5, 0.97]]}
      material: {law: neo-hookean, mu: 0.59, nu: 0.4995}
      fracture: {Gc: 0.2, sigma_ts: 2.0, sigma_hs: 1.5, eps: 0.02}
      stretches: {stop: 1.12}
      stop: {arm_growth: 0.4}
      solver: {time_limit: null, max_total_passes: 5000}

# Figures: a row of panels each. Panel kinds (docs/workflow.md): G (G^H, G^V vs λ), ratio
# (G^H/G^V vs λ), ratio_vs_a, modemap, contours (phase field z), force, prediction.
# The design question over the ν × D/H grid (solver predict for each design): the initiating
# arm, λ_c, force and G^H/G^V with the margin's verdict (a finer tip mesh and finer steps),
# one row per design and G_c/μ, in results/predictions/layer.csv.
predictions:
  layer: {jcurves: layer, Gc_over_mu: [0.01, 0.1, 1.0]}

figures:
  fig1:
    title: "Nucleation without pre-crack: (a) disc, D/H = 10 (axisymmetric), (b, c) natural rubber, D/H = 5 (plane strain)"
    panels:
      - {kind: contours, phasefield: fig1c}
      - {kind: contours, phasefield: fig1e}
      - {kind: contours, phasefield: fig1e, deformed: true}
      - {kind: force, phasefield: [fig1c], title: "(a): force on the disc"}
  fig2:
    title: "Cross crack (ν = 0.4995, D/H = 10) and horizontal vs vertical initial cracks"
    panels:
      - {kind: contours, phasefield: fig2_cross, deformed: true}
      - {kind: contours, phasefield: fig2}
      - {kind: force, phasefield: fig2}
  fig3:
    title: "Influence of ν (D/H = 10, G_c/μ = 0.1 mm)"
    panels:
      - {kind: contours, phasefield: fig3}
      - {kind: G, jcurves: fig3, Gc: [0.1]}
      - {kind: ratio, jcurves: fig3}
  fig4:
    title: "Influence of D/H, of the material law and of the crack position (ν = 0.4995)"
    panels:
      - {kind: ratio, jcurves: fig4_neo_hookean, title: "neo-Hookean"}
      - {kind: ratio, jcurves: fig4_power_law, title: "power law in I1, α = 4"}
      - {kind: ratio, jcurves: fig4_position, title: "D/H = 5: cross at the centre or near the plate"}
  fig5:
    title: "Influence of G_c/μ (ν = 0.45; D/H = 10 and 20)"
    panels:
      - {kind: ratio, jcurves: fig5}
      - {kind: contours, phasefield: fig5, title: "phase field z at the end of each run"}
  fig6:
    title: "Horizontal-only vs vertical-only crack of length a (D/H = 10, ν = 0.4995)"
    panels:
      - {kind: ratio_vs_a, jcurves: fig6, stretches: [1.02, 1.05, 1.1]}
  modemap:
    title: "Failure-mode map from the J-curves (cross crack, a = 0.1 mm, D = 10 mm)"
    panels:
      - {kind: modemap, jcurves: layer, Gc_over_mu: [0.01, 0.1, 1.0]}
  prediction:
    title: "J-curve prediction against the phase-field outcome"
    panels:
      - {kind: prediction, jcurves: layer, phasefield: [fig3, fig5]}
