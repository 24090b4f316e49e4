"""The harness: how a scene becomes two models' runs, and their runs a report.

    scenes/    read and check a scene file; turn it into each model's inputs
    runs/      run a model on a scene; result files and what they were computed from
    metrics/   compare two results: metrics of their series, the acceptance check
    report/    the validation report's pipeline, the paper's claims, the pages
    quantities the names every part shares: columns, metrics, acceptance keys
    cli        ``beamval``
"""
