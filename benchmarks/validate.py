"""The validation report: every physical check of boat_gym with its expected
value, measured value, tolerance and verdict (see :mod:`boat_gym.validation`).

Prints JSON (one object: the rows, the failures, the wall time) and, with
``--write-docs``, replaces the table in ``docs/physics.md`` between the
``<!-- validation:begin -->`` and ``<!-- validation:end -->`` markers.
Exits 1 when a check (not a plausibility row) fails.

    python benchmarks/validate.py [--quick] [--only NAME ...] [--write-docs]
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DOC = os.path.join(ROOT, "docs", "physics.md")
BEGIN, END = "<!-- validation:begin -->", "<!-- validation:end -->"


def write_docs(table: str, quick: bool) -> None:
    with open(DOC, encoding="utf-8") as fh:
        text = fh.read()
    if BEGIN not in text or END not in text:
        raise SystemExit(f"{DOC} has no {BEGIN} ... {END} markers")
    head, rest = text.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    mode = "quick" if quick else "full"
    body = (
        f"\n_Made by `python benchmarks/validate.py{' --quick' if quick else ''} --write-docs` "
        f"({mode} run)._\n\n{table}\n"
    )
    with open(DOC, "w", encoding="utf-8") as fh:
        fh.write(head + BEGIN + body + END + tail)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=" ".join(__doc__.split("\n\n")[0].split()))
    parser.add_argument("--quick", action="store_true", help="the short versions the tests run")
    parser.add_argument("--only", nargs="+", metavar="NAME", help="run only these checks")
    parser.add_argument(
        "--write-docs", action="store_true", help="write the table into docs/physics.md"
    )
    args = parser.parse_args(argv)

    sys.path.insert(0, ROOT)
    import boat_gym._taichi  # noqa: F401  (Taichi quietly, before any output)
    from boat_gym import validation

    t0 = time.perf_counter()
    unknown = sorted(set(args.only or ()) - set(validation.CHECKS))
    if unknown:
        parser.error(f"--only: unknown check(s) {unknown}; allowed: {sorted(validation.CHECKS)}")
    rows = validation.run(args.only, quick=args.quick, log=lambda s: print(s, file=sys.stderr))
    failed = [r.name for r in rows if not r.passed and r.kind == "check"]
    out = {
        "quick": args.quick,
        "seconds": round(time.perf_counter() - t0, 1),
        "failed": failed,
        "plausibility_failed": [r.name for r in rows if not r.passed and r.kind != "check"],
        "rows": [r.to_dict() for r in rows],
    }
    print(json.dumps(out, indent=1))
    table = validation.markdown_table(rows)
    print(table, file=sys.stderr)
    if args.write_docs:
        write_docs(table, args.quick)
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
