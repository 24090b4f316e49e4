"""Studies: what accuracy costs in time. ``design`` says which configurations run (sweeps,
presets), ``store`` keeps every run under a key of what it was computed from, ``study`` runs and
judges them against one FE reference (``study.csv``), ``page`` draws ``study.html``."""
