"""Triangle meshes for the cases' walls (ASCII STL), shared by their make_case.py scripts."""


def rect(p0, e1, e2):
    """Two triangles of the rectangle p0, p0 + e1, p0 + e1 + e2, p0 + e2."""
    a = p0
    b = [p0[i] + e1[i] for i in range(3)]
    c = [p0[i] + e1[i] + e2[i] for i in range(3)]
    d = [p0[i] + e2[i] for i in range(3)]
    return [(a, b, c), (a, c, d)]


def write_stl(path, name, triangles):
    with open(path, "w") as f:
        f.write(f"solid {name}\n")
        for t in triangles:
            f.write("  facet normal 0 0 0\n    outer loop\n")
            for v in t:
                f.write(f"      vertex {v[0]:.9g} {v[1]:.9g} {v[2]:.9g}\n")
            f.write("    endloop\n  endfacet\n")
        f.write(f"endsolid {name}\n")
