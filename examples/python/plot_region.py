#!/usr/bin/env python3
"""Plots the balance region of a contact set with matplotlib (the hrp4_balance module).

    /usr/bin/python3 plot_region.py STANCE.json|STANCE.xml [--out region.png] [--static]

3D regions: the faces and the Chebyshev centre; static polygons: the polygon, the contacts
and the centre's inscribed disc.
"""
import argparse
import json

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

import hrp4_balance  # noqa: E402


def contact_points(path):
    try:
        with open(path) as f:
            stance = json.load(f)
    except (ValueError, OSError):
        return []  # XML: no contacts drawn
    points = []
    for c in stance.get("contacts", []):
        points.extend([c["position"]] if "position" in c else c.get("surface", []))
    return points


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("contact_set")
    parser.add_argument("--out", default="region.png")
    parser.add_argument("--static", action="store_true", help="static CoM polygon (2D)")
    args = parser.parse_args()

    region = hrp4_balance.compute_region(args.contact_set, static=args.static)
    if not region.ok:
        raise SystemExit(f"plot_region.py: {region.status}: {region.message}")
    centre, radius = region.chebyshev_center()
    points = contact_points(args.contact_set)
    fig = plt.figure(figsize=(7, 6))
    if region.dimension == 2:
        ax = fig.add_subplot()
        v = region.vertices
        ax.fill(v[:, 0], v[:, 1], alpha=0.3, label="static CoM region")
        ax.add_patch(plt.Circle(centre, radius, fill=False, ls="--", label="largest disc"))
        if points:
            ax.plot([p[0] for p in points], [p[1] for p in points], "k.", label="contacts")
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
    else:
        ax = fig.add_subplot(projection="3d")
        faces = [[region.vertices[i] for i in face] for face in region.faces]
        ax.add_collection3d(Poly3DCollection(faces, alpha=0.3, edgecolor="k", linewidth=0.3))
        lo, hi = region.vertices.min(axis=0), region.vertices.max(axis=0)
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.set_zlim(lo[2], hi[2])
        ax.scatter(*centre, color="r", label=f"Chebyshev centre (r = {radius:.3f} m)")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_zlabel("z (m)")
    ax.set_title(f"{region.stats['method']} region: {len(region.vertices)} vertices, "
                 f"{len(region.halfspaces)} half-spaces")
    ax.legend(loc="upper right")
    fig.savefig(args.out, dpi=120)
    print(f"{args.out}: {region}")


if __name__ == "__main__":
    main()
