"""Hertz as a user writes it: the lower half of a cylinder (radius 20 mm,
centre (0, R)) pressed on an elastic block (24 mm x 12 mm, top at y = 0),
quadrilaterals refined towards the first contact point (0, 0), Gmsh's
defaults otherwise (the recombination into quadrilaterals asked for).

Regenerate (from this directory):
    /work/venv-gmsh/bin/python hertz_arc.py [scale]
which writes hertz_cylinder.msh and hertz_block.msh (MSH 4.1). `scale`
(default 1) divides every element size: 2 gives the finer meshes of the
ignored test, written as hertz_cylinder_fine.msh and hertz_block_fine.msh.

Physical groups: cylinder "arc" (the whole lower half circle) and "top";
block "top" and "bottom".
"""
import sys

import gmsh

R = 0.02
FINE = 0.2e-3  # element size at the contact point (cylinder)
COARSE = 4e-3  # element size far from it
WIDTH, DEPTH = 0.024, 0.012
BLOCK_RATIO = 1.3  # the block's elements near the contact over the cylinder's


def quads():
    gmsh.option.setNumber("Mesh.RecombineAll", 1)
    gmsh.option.setNumber("Mesh.Algorithm", 8)
    gmsh.option.setNumber("Mesh.SubdivisionAlgorithm", 1)


def cylinder(scale, name):
    gmsh.model.add("cylinder")
    geo = gmsh.model.geo
    fine, coarse = FINE / scale, COARSE / scale
    centre = geo.addPoint(0, R, 0, coarse)
    right = geo.addPoint(R, R, 0, coarse)
    bottom = geo.addPoint(0, 0, 0, fine)
    left = geo.addPoint(-R, R, 0, coarse)
    a1 = geo.addCircleArc(right, centre, bottom)
    a2 = geo.addCircleArc(bottom, centre, left)
    top = geo.addLine(left, right)
    loop = geo.addCurveLoop([a1, a2, top])
    surface = geo.addPlaneSurface([loop])
    geo.synchronize()
    gmsh.model.addPhysicalGroup(1, [a1, a2], name="arc")
    gmsh.model.addPhysicalGroup(1, [top], name="top")
    gmsh.model.addPhysicalGroup(2, [surface], name="cylinder")
    quads()
    gmsh.model.mesh.generate(2)
    gmsh.write(name)


def block(scale, name):
    gmsh.model.add("block")
    geo = gmsh.model.geo
    fine, coarse = BLOCK_RATIO * FINE / scale, COARSE / scale
    w, d = WIDTH / 2, DEPTH
    p1 = geo.addPoint(-w, -d, 0, coarse)
    p2 = geo.addPoint(w, -d, 0, coarse)
    p3 = geo.addPoint(w, 0, 0, coarse)
    p4 = geo.addPoint(0, 0, 0, fine)
    p5 = geo.addPoint(-w, 0, 0, coarse)
    bottom = geo.addLine(p1, p2)
    right = geo.addLine(p2, p3)
    top1 = geo.addLine(p3, p4)
    top2 = geo.addLine(p4, p5)
    left = geo.addLine(p5, p1)
    loop = geo.addCurveLoop([bottom, right, top1, top2, left])
    surface = geo.addPlaneSurface([loop])
    geo.synchronize()
    gmsh.model.addPhysicalGroup(1, [top1, top2], name="top")
    gmsh.model.addPhysicalGroup(1, [bottom], name="bottom")
    gmsh.model.addPhysicalGroup(2, [surface], name="block")
    quads()
    gmsh.model.mesh.generate(2)
    gmsh.write(name)


if __name__ == "__main__":
    scale = float(sys.argv[1]) if len(sys.argv) > 1 else 1.0
    suffix = "" if scale == 1.0 else "_fine"
    gmsh.initialize()
    gmsh.option.setNumber("General.Terminal", 0)
    cylinder(scale, f"hertz_cylinder{suffix}.msh")
    block(scale, f"hertz_block{suffix}.msh")
    gmsh.finalize()
