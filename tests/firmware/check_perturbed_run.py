#!/usr/bin/env python3
"""Checks the JSON summary of one hrp4-controller --perturb run against the issue's targets:
the draw of this seed is reported, no fall, no QP failure, the CoM inside the region on every
tick, and the run completed (or reached --duration-s) or stopped safely with a named reason.
With --completed: no safe stop (the guarded approach and descent find the perturbed table
and box); with --min-box-m D: the box moved at least D m (the simulator's ground truth)."""
import json
import sys


def main():
    path, seed = sys.argv[1], int(sys.argv[sys.argv.index("--seed") + 1])
    s = json.load(open(path))
    errors = []
    p = s.get("perturbation")
    if not isinstance(p, dict) or p.get("seed") != seed:
        errors.append("perturbation of seed %d not reported: %r" % (seed, p))
    elif not (5.0 <= p["box_mass_kg"] < 12.5 and len(p["pushes"]) == 3):
        errors.append("draw out of its ranges: %r" % p)
    if s["fell"]:
        errors.append("the robot fell")
    if s["qp_failures"] != 0:
        errors.append("%d QP failures" % s["qp_failures"])
    if s["com_outside_region_ticks"] != 0:
        errors.append("CoM outside the region on %d ticks" % s["com_outside_region_ticks"])
    if s["outcome"] not in ("completed", "safe_stop"):
        errors.append("outcome %s" % s["outcome"])
    d = s["detected_fault"]
    if d is not None and not d.get("fault"):
        errors.append("a safe stop without its reason: %r" % d)
    if "--completed" in sys.argv and (s["outcome"] != "completed" or d is not None):
        errors.append("not completed: outcome %s, detected fault %r" % (s["outcome"], d))
    if "--min-box-m" in sys.argv:
        least = float(sys.argv[sys.argv.index("--min-box-m") + 1])
        moved = s.get("box_displacement_m")
        if moved is None or not moved >= least:
            errors.append("box moved %r m, expected at least %g m" % (moved, least))
    for e in errors:
        print("%s: %s" % (path, e), file=sys.stderr)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
