# Meshes of every element kind and every MSH version contact2d reads, made
# with the Gmsh Python API (pip install gmsh; these were made with 4.15.2).
# Regenerate: python3 kinds.py (in this directory).
import gmsh


def disk(lc):
    """A disk of radius 0.05 centred at (0, 0.06), its boundary a physical curve."""
    gmsh.model.add("disk")
    occ = gmsh.model.occ
    occ.addDisk(0.0, 0.06, 0.0, 0.05, 0.05, 1)
    occ.synchronize()
    gmsh.model.addPhysicalGroup(1, [1], name="rim")
    gmsh.model.addPhysicalGroup(2, [1], name="disk")
    gmsh.option.setNumber("Mesh.MeshSizeMin", lc)
    gmsh.option.setNumber("Mesh.MeshSizeMax", lc)


def plate(recombine, order, incomplete=0, mixed=False):
    """A 2 x 1 plate with physical curves bottom, right, top, left; `mixed`
    recombines the left half only."""
    gmsh.model.add("plate")
    gmsh.option.setNumber("Mesh.MeshSizeMin", 0.0)
    gmsh.option.setNumber("Mesh.MeshSizeMax", 0.5)
    geo = gmsh.model.geo
    if mixed:
        pts = [geo.addPoint(x, y, 0, 0.5) for x, y in [(0, 0), (1, 0), (2, 0), (2, 1), (1, 1), (0, 1)]]
        lines = [geo.addLine(pts[k], pts[(k + 1) % 6]) for k in range(6)]
        middle = geo.addLine(pts[1], pts[4])
        left = geo.addPlaneSurface([geo.addCurveLoop([lines[0], middle, lines[4], lines[5]])])
        right = geo.addPlaneSurface([geo.addCurveLoop([lines[1], lines[2], lines[3], -middle])])
        geo.synchronize()
        gmsh.model.mesh.setRecombine(2, left)
        gmsh.model.addPhysicalGroup(1, [lines[0], lines[1]], name="bottom")
        gmsh.model.addPhysicalGroup(2, [left, right], name="plate")
    else:
        pts = [geo.addPoint(x, y, 0, 0.5) for x, y in [(0, 0), (2, 0), (2, 1), (0, 1)]]
        lines = [geo.addLine(pts[k], pts[(k + 1) % 4]) for k in range(4)]
        surface = geo.addPlaneSurface([geo.addCurveLoop(lines)])
        geo.synchronize()
        if recombine:
            gmsh.model.mesh.setRecombine(2, surface)
        for name, line in zip(["bottom", "right", "top", "left"], lines):
            gmsh.model.addPhysicalGroup(1, [line], name=name)
        gmsh.model.addPhysicalGroup(2, [surface], name="plate")
    gmsh.option.setNumber("Mesh.SecondOrderIncomplete", incomplete)
    gmsh.model.mesh.generate(2)
    if order > 1:
        gmsh.model.mesh.setOrder(order)


def ascii40_to_binary(source, target):
    """Gmsh writes MSH 4.0 in ASCII only: the binary file of the same mesh,
    following the MSH 4.0 format description (counts as 8-byte unsigned
    longs, tags and types as 4-byte ints, little-endian here)."""
    import struct
    lines = open(source).read().split("\n")
    out = bytearray()
    ul = lambda v: struct.pack("<Q", int(v))
    it = lambda v: struct.pack("<i", int(v))
    db = lambda v: struct.pack("<d", float(v))
    k = 0
    while k < len(lines):
        line = lines[k]
        k += 1
        if line == "$MeshFormat":
            out += b"$MeshFormat\n4 1 8\n" + it(1) + b"\n$EndMeshFormat\n"
            k += 2
        elif line == "$PhysicalNames":
            end = lines.index("$EndPhysicalNames", k)
            out += ("\n".join(lines[k - 1:end + 1]) + "\n").encode()
            k = end + 1
        elif line == "$Entities":
            counts = [int(v) for v in lines[k].split()]
            k += 1
            out += b"$Entities\n" + b"".join(ul(c) for c in counts)
            for dim, count in enumerate(counts):
                for _ in range(count):
                    v = lines[k].split()
                    k += 1
                    out += it(v[0]) + b"".join(db(x) for x in v[1:7])
                    n = int(v[7])
                    out += ul(n) + b"".join(it(x) for x in v[8:8 + n])
                    if dim > 0:
                        rest = v[8 + n:]
                        out += ul(rest[0]) + b"".join(it(x) for x in rest[1:])
            out += b"\n$EndEntities\n"
            k += 1
        elif line == "$Nodes":
            blocks, total = lines[k].split()
            k += 1
            out += b"$Nodes\n" + ul(blocks) + ul(total)
            for _ in range(int(blocks)):
                tag, dim, parametric, n = lines[k].split()
                k += 1
                out += it(tag) + it(dim) + it(parametric) + ul(n)
                for _ in range(int(n)):
                    v = lines[k].split()
                    k += 1
                    out += it(v[0]) + b"".join(db(x) for x in v[1:])
            out += b"\n$EndNodes\n"
            k += 1
        elif line == "$Elements":
            blocks, total = lines[k].split()
            k += 1
            out += b"$Elements\n" + ul(blocks) + ul(total)
            for _ in range(int(blocks)):
                tag, dim, kind, n = lines[k].split()
                k += 1
                out += it(tag) + it(dim) + it(kind) + ul(n)
                for _ in range(int(n)):
                    out += b"".join(it(x) for x in lines[k].split())
                    k += 1
            out += b"\n$EndElements\n"
            k += 1
    open(target, "wb").write(bytes(out))


def write(name, version, binary=False):
    gmsh.option.setNumber("Mesh.MshFileVersion", version)
    gmsh.option.setNumber("Mesh.Binary", 1 if binary else 0)
    gmsh.write(name)


gmsh.initialize()
gmsh.option.setNumber("General.Terminal", 0)
# Gmsh's default 2D mesh of a disk: triangles, in every version.
disk(0.02)
gmsh.model.mesh.generate(2)
for version, tag in [(2.2, "22"), (4.0, "40"), (4.1, "41")]:
    write(f"disk_msh{tag}.msh", version)
    if version == 4.0:
        ascii40_to_binary("disk_msh40.msh", "disk_msh40_binary.msh")
    else:
        write(f"disk_msh{tag}_binary.msh", version, binary=True)
gmsh.model.remove()
for name, args in [
    ("plate_t6", dict(recombine=False, order=2)),
    ("plate_q9", dict(recombine=True, order=2)),
    ("plate_q8", dict(recombine=True, order=2, incomplete=1)),
    ("plate_t3_q4", dict(recombine=False, order=1, mixed=True)),
    ("plate_t6_q9", dict(recombine=False, order=2, mixed=True)),
    ("plate_t10", dict(recombine=False, order=3)),
]:
    plate(**args)
    write(f"{name}.msh", 4.1)
    if name == "plate_t6":
        write("plate_t6_msh22_binary.msh", 2.2, binary=True)
    gmsh.model.remove()
gmsh.finalize()
