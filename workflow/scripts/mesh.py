"""Mesh one geometry (snakemake script): a J-curve layer, or a phase-field layer refined
along its growth paths; with its checksum (solver.integrity)."""
import sys

from solver import config as cfgmod
from solver.geometry import build_mesh
from solver.integrity import write_mesh_sum
from solver.pfrun import layer_geometry

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
case = snakemake.params.case
geom = cfgmod.geometry(case) if snakemake.params.kind == "jcurve" else layer_geometry(case)
print(build_mesh(geom, snakemake.output.mesh))
write_mesh_sum(snakemake.output.mesh)
