rule jcurve_figure:
    input: lambda w: [f"results/runs/jcurve/{p}/jcurve.csv" for p in STUDY_CASES[w.study]]
    output:
        png="results/figures/{study}_jcurves.png",
        pdf="results/figures/{study}_jcurves.pdf",
        csv="results/figures/{study}_jcurves.csv",
    params: cases=lambda w: STUDY_CASES[w.study]
    log: "results/logs/figures/{study}_jcurves.log"
    script: "../scripts/jcurve_figure.py"


rule fig3:
    input: rules.jcurve_figure.output.png.format(study="fig3")
