"""G–λ and G^H/G^V–λ of one study, with the table behind it (snakemake script)."""
import json
import sys
from pathlib import Path

from solver.figures import jcurve_figure

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
runs = []
for csv in snakemake.input:
    side = json.loads((Path(csv).parent / "jcurve.json").read_text())
    runs.append((csv, side))
jcurve_figure(runs, snakemake.output.png, snakemake.output.pdf, snakemake.output.csv)
