"""Metrics: plain functions of time series (``series``) and the comparison of one scene's two
results with its acceptance check (``compare``)."""
