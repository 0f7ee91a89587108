"""Mesh half_disk_triangles.geo with Gmsh's default settings (linear
triangles) and write half_disk_triangles.msh (MSH 4.1, ASCII).

    /path/to/python make_half_disk_triangles.py   (needs the gmsh module)
"""
import os

import gmsh

here = os.path.dirname(os.path.abspath(__file__))
gmsh.initialize()
gmsh.option.setNumber("General.Terminal", 0)
gmsh.open(os.path.join(here, "half_disk_triangles.geo"))
gmsh.model.mesh.generate(2)
gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
gmsh.write(os.path.join(here, "half_disk_triangles.msh"))
gmsh.finalize()
