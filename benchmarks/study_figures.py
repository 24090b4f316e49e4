"""The figures of the preset studies: run them, then print what each says.

    python benchmarks/study_figures.py [--store DIR] [--out DIR]

Runs ``beamval study modes`` on the paper's single and double elasto-plastic pendulums and
``beamval study fem`` on the single one (with a store, so a second call only prints), then prints
per scene the errors and wall times of 1, 3, 6 and 10 transverse modes, the cheapest configuration
within 1 % RMS in the midspan moment, and whether any modal configuration is cheaper than an FE
level of equal or worse accuracy. A benchmark that prints figures, not a test.
"""
from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from comparisons.studies.study import read_csv  # noqa: E402

STUDIES = (("modes", "paper_single_epp"), ("modes", "paper_double_epp"), ("fem", "paper_single_epp"))
QUANTITIES = ("w_mid_1", "M_mid_1", "eps_p_bot_1")


def run(preset: str, scene: str, out: Path, store: Path) -> float:
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "comparisons.cli", "study", preset, scene, "--out", str(out),
                    "--store", str(store), "--quiet"], check=True, cwd=ROOT)
    return time.perf_counter() - t0


def modes_rows(rows):
    return {r["transverse_modes"]: r for r in rows if r["model"] == "modal"
            and r.get("transverse_modes") is not None and r.get("grid") is None}


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--store", default=str(ROOT / "results" / "store"))
    p.add_argument("--out", default=str(ROOT / "results" / "studies"))
    args = p.parse_args()
    out = Path(args.out)
    tables = {}
    for preset, scene in STUDIES:
        folder = out / f"{preset}-{scene}"
        wall = run(preset, scene, folder, Path(args.store))
        tables[preset, scene] = read_csv(folder / "study.csv")
        print(f"beamval study {preset} {scene}: {wall:.0f} s wall, {len(tables[preset, scene])} points, {folder}")
    for scene in ("paper_single_epp", "paper_double_epp"):
        rows = tables["modes", scene]
        print(f"\n{scene}: transverse modes (the scene's other options), RMS error / peak and wall time")
        for n, r in sorted(modes_rows(rows).items()):
            if n in (1, 3, 6, 10):
                print(f"  {n:2d} modes: " + ", ".join(f"{q} {r[f'{q}.rms_rel']:.3g}" for q in QUANTITIES)
                      + f"; {r['wall_s']:.3g} s")
        ok = [r for r in rows if isinstance(r.get("M_mid_1.rms_rel"), float) and r["M_mid_1.rms_rel"] <= 0.01]
        best = min(ok, key=lambda r: r["wall_s"], default=None)
        print("  cheapest within 1 % RMS in M_mid_1: "
              + (f"{best['label']} ({best['M_mid_1.rms_rel']:.3g}, {best['wall_s']:.3g} s)" if best else "none"))
    fem = [r for r in tables["fem", "paper_single_epp"] if r["model"] == "fem"]
    modal = tables["modes", "paper_single_epp"]
    print("\npaper_single_epp: FE levels against the reference, and the cheapest modal point at least as accurate")
    for r in sorted(fem, key=lambda r: r["wall_s"]):
        e = r["M_mid_1.rms_rel"]
        better = [m for m in modal if isinstance(m.get("M_mid_1.rms_rel"), float) and m["M_mid_1.rms_rel"] <= e]
        cheapest = min(better, key=lambda m: m["wall_s"], default=None)
        verdict = (f"modal {cheapest['label'].partition(': ')[2]} in {cheapest['wall_s']:.3g} s"
                   + (" (cheaper)" if cheapest["wall_s"] < r["wall_s"] else " (dearer)") if cheapest else "no modal point")
        print(f"  {r['label']}: M_mid_1 {e:.3g} in {r['wall_s']:.3g} s; {verdict}")


if __name__ == "__main__":
    main()
