"""Hull-mesh and substep convergence: what users see (top speed, steady
turning diameter, heave and roll response in regular waves) as the hull mesh
is authored coarser or subdivided, and as the 0.1 s control step is split
into fewer or more physics steps (see :mod:`boat_gym.convergence`).

Prints JSON and, with ``--write-docs``, writes the table into
``docs/physics.md`` between ``<!-- convergence:begin -->`` and
``<!-- convergence:end -->``.

    python benchmarks/hull_convergence.py [--quick] [--write-docs]
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DOC = os.path.join(ROOT, "docs", "physics.md")
BEGIN, END = "<!-- convergence:begin -->", "<!-- convergence:end -->"
KEYS = ("top_speed", "turning_diameter", "heave_rao", "roll_rao")
UNITS = {"top_speed": "m/s", "turning_diameter": "m", "heave_rao": "", "roll_rao": ""}


def table(studies: dict) -> str:
    head = "| knob | setting | " + " | ".join(f"{k} ({UNITS[k]})" if UNITS[k] else k for k in KEYS)
    lines = [head + " |", "|---|---|" + "---|" * len(KEYS)]
    for knob, rows in studies.items():
        for r, d in zip(rows["rows"], rows["deviation"], strict=True):
            cells = " | ".join(f"{r[k]:.4g} ({100 * d[k]:.1f}%)" for k in KEYS)
            lines.append(f"| {knob} | {r['setting']} | {cells} |")
    lines.append("")
    lines.append("In brackets: the deviation from the finest setting of the same knob.")
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=" ".join(__doc__.split("\n\n")[0].split()))
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--write-docs", action="store_true")
    args = parser.parse_args(argv)
    sys.path.insert(0, ROOT)
    import boat_gym._taichi  # noqa: F401
    from boat_gym import convergence as C

    t0 = time.perf_counter()
    studies = {}
    for knob, fn in (("hull", C.hull_study), ("substeps", C.substep_study)):
        rows = fn(quick=args.quick)
        studies[knob] = {"rows": rows, "deviation": C.relative_to_finest(rows, KEYS)}
        print(f"{knob}: {time.perf_counter() - t0:.0f} s", file=sys.stderr)
    out = {"quick": args.quick, "seconds": round(time.perf_counter() - t0, 1), "studies": studies}
    print(json.dumps(out, indent=1))
    text = table(studies)
    print(text, file=sys.stderr)
    if args.write_docs:
        with open(DOC, encoding="utf-8") as fh:
            doc = fh.read()
        head, rest = doc.split(BEGIN, 1)
        _, tail = rest.split(END, 1)
        note = f"\n_Made by `python benchmarks/hull_convergence.py{' --quick' if args.quick else ''} --write-docs`._\n\n"
        with open(DOC, "w", encoding="utf-8") as fh:
            fh.write(head + BEGIN + note + text + "\n" + END + tail)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
