"""Scene input: a TOML scene file read and checked whole (``reader``), then turned into each
model's inputs (``to_modal``, ``to_fem``; ``histories`` for prescribed clamp rotations).
``bundled/`` holds the scenes that ship with the package."""
