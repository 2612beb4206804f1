#!/usr/bin/python3
"""STL meshes of a direct shear box for LIGGGHTS (the blind benchmark's second engine).

The two halves are rigid meshes, each made only of the faces that push on grains in x, so that
their forces are the shear force: the lower half's two x-walls (0 <= z <= h/2) and a flange at
z = h/2 left of its left wall (it slides under the upper half's grains as the lower half moves
+x), the upper half's two x-walls (h/2 <= z <= top) and a flange at z = h/2 right of its right
wall (over the lower half's grains that leave the upper half's footprint). The floor and the
y-walls are frictionless planes in the input, the same for both halves.

Usage: box_meshes.py L H TOP FLANGE OUT_DIR   (metres; writes lower.stl and upper.stl)
"""
import sys


def quad(a, b, c, d):
    """Two triangles of the quadrilateral a-b-c-d (in order around it)."""
    return [(a, b, c), (a, c, d)]


def write(path, triangles):
    with open(path, "w") as f:
        f.write("solid box\n")
        for t in triangles:
            f.write(" facet normal 0 0 0\n  outer loop\n")
            for v in t:
                f.write("   vertex %.9e %.9e %.9e\n" % v)
            f.write("  endloop\n endfacet\n")
        f.write("endsolid box\n")


def x_wall(x, z0, z1, length):
    return quad((x, 0.0, z0), (x, length, z0), (x, length, z1), (x, 0.0, z1))


def flange(x0, x1, z, length):
    return quad((x0, 0.0, z), (x1, 0.0, z), (x1, length, z), (x0, length, z))


def main():
    length, height, top, width, out = float(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]), sys.argv[5]
    half = 0.5 * height
    write(f"{out}/lower.stl", x_wall(0.0, 0.0, half, length) + x_wall(length, 0.0, half, length) +
          flange(-width, 0.0, half, length))
    write(f"{out}/upper.stl", x_wall(0.0, half, top, length) + x_wall(length, half, top, length) +
          flange(length, length + width, half, length))


if __name__ == "__main__":
    main()
