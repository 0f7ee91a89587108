// The half disk of half_disk.geo (radius 1, flat side up, the same
// physical names) meshed with Gmsh's DEFAULT settings: linear triangles.
// Regenerate:  gmsh -2 -format msh41 half_disk_triangles.geo -o half_disk_triangles.msh
//        or:   python make_half_disk_triangles.py  (the Gmsh Python module)
lc = 0.25;
Point(1) = {0, 0, 0, lc};
Point(2) = {1, 0, 0, lc};
Point(3) = {0, -1, 0, lc/3};
Point(4) = {-1, 0, 0, lc};
Circle(1) = {2, 1, 3};
Circle(2) = {3, 1, 4};
Line(3) = {4, 2};
Curve Loop(1) = {1, 2, 3};
Plane Surface(1) = {1};
Physical Curve("contact") = {1, 2};
Physical Curve("top") = {3};
Physical Surface("cylinder") = {1};
