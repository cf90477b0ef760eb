"""Mesh one geometry (snakemake script)."""
import sys

from solver import config as cfgmod
from solver.geometry import build_mesh

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
stats = build_mesh(cfgmod.geometry(snakemake.params.case), snakemake.output[0])
print(stats)
