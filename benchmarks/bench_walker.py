"""Walker benchmark script: see :mod:`passym.bench.walker`. Writes JSON and prints it.

python benchmarks/bench_walker.py --out benchmarks/results/walker.json
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from passym.bench.walker import run
from passym.core.files import write_atomic


def main() -> None:
    ap = argparse.ArgumentParser(description="walker-steps/s: batch kernel vs solve_ivp")
    ap.add_argument("--out", type=Path, default=Path("benchmarks/results/walker.json"))
    ap.add_argument("--seconds", type=float, default=2.0, help="time budget per measurement")
    ap.add_argument("--starts", type=int, default=128, help="starts per batch call")
    ap.add_argument("--steps", type=int, default=20, help="steps per walk")
    args = ap.parse_args()
    text = json.dumps(run(seconds=args.seconds, starts=args.starts, steps=args.steps), indent=2)
    write_atomic(args.out, text + "\n")
    print(text)


if __name__ == "__main__":
    main()
