# A disk of second-order triangles (T6) for the surface-contact drop test
# (tests/dynamics/curved_contact.rs): Gmsh's default 2D mesher, the size
# set as in kinds.py's disk, then raised to order 2 (curved edges on the
# rim). Made with the Gmsh Python API 4.15.2. Regenerate:
# python3 disk_t6.py (in this directory).
import gmsh

gmsh.initialize()
gmsh.option.setNumber("General.Terminal", 0)
gmsh.model.add("disk")
occ = gmsh.model.occ
occ.addDisk(0.0, 0.06, 0.0, 0.05, 0.05, 1)
occ.synchronize()
gmsh.model.addPhysicalGroup(1, [1], name="rim")
gmsh.model.addPhysicalGroup(2, [1], name="disk")
gmsh.option.setNumber("Mesh.MeshSizeMin", 0.02)
gmsh.option.setNumber("Mesh.MeshSizeMax", 0.02)
gmsh.model.mesh.generate(2)
gmsh.model.mesh.setOrder(2)
gmsh.write("disk_t6.msh")
gmsh.finalize()
