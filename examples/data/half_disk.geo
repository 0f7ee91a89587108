// The lower half of a disk of radius 1 centred at the origin (a cylinder
// section for Hertz contact), flat side up, meshed with quadrilaterals only.
// Regenerate:  gmsh -2 -format msh41 half_disk.geo -o half_disk.msh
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
Mesh.RecombineAll = 1;
Mesh.Algorithm = 8;            // Frontal-Delaunay for quads
Mesh.SubdivisionAlgorithm = 1; // split what recombination leaves: all quadrilaterals
Mesh.ElementOrder = 1;
Physical Curve("contact") = {1, 2};
Physical Curve("top") = {3};
Physical Surface("cylinder") = {1};
