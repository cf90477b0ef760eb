# CI smoke study: the whole graph on tiny meshes in well under a minute.
fidelity: smoke
jcurves:
  fig3:
    base:
      geometry: {D: 10.0, H: 1.0, crack: cross, a: 0.1}
      material: {law: neo-hookean, mu: 1.0}
      stretches: {stop: 1.1}
    grid:
      material.nu: [0.25, 0.4995]
