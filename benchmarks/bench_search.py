"""Walker search benchmark (see :mod:`passym.bench.search`): candidates per second
in-process and on 1 and 2 Dask workers, the kernel fraction and the plain-C reference's
walker-steps/s measured in the same run. Writes JSON (``--out``) and prints it.

    python benchmarks/bench_search.py --out benchmarks/results/search.json
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from passym.bench.search import run
from passym.core.files import write_atomic


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--budget", type=int, default=2048)
    ap.add_argument("--chunk-size", type=int, default=None, help="default: the search's")
    ap.add_argument("--workers", type=int, nargs="*", default=[1, 2])
    ap.add_argument(
        "--route-candidates", type=int, default=512, help="0: skip the Python-route comparison"
    )
    ap.add_argument("--repeats", type=int, default=3, help="timed runs per runner (median)")
    ap.add_argument("--out", type=Path, default=None)
    args = ap.parse_args()
    res = run(
        budget=args.budget,
        chunk_size=args.chunk_size,
        workers=tuple(args.workers),
        route_candidates=args.route_candidates,
        repeats=args.repeats,
    )
    text = json.dumps(res.to_dict(), indent=2)
    if args.out:
        write_atomic(args.out, text + "\n")
    print(text)


if __name__ == "__main__":
    main()
