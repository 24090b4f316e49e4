"""Runs and their results: one model on one scene (``run``), many at once (``parallel``), the
result files (``results``) and what they were computed from (``provenance``), the beam shapes
kept for pictures (``snapshots``), and the speed benchmark (``bench``)."""
