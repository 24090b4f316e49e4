"""Times the FE reference on the paper's pendulums and writes the figures as JSON.

    python benchmarks/bench_fem.py [--quick] [--out bench_fem.json]
"""
import argparse
import json

from fem_reference.benchmark import format_benchmark, run_benchmark


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", default="bench_fem.json")
    args = ap.parse_args()
    report = run_benchmark(quick=args.quick)
    print(format_benchmark(report))
    with open(args.out, "w") as fh:
        json.dump(report, fh, indent=2)


if __name__ == "__main__":
    main()
