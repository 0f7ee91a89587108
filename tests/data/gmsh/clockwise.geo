// A unit square whose surface is defined by a clockwise curve loop: Gmsh
// numbers its quadrilaterals clockwise (normal along -z).
// Regenerate:  gmsh -2 -format msh41 clockwise.geo -o clockwise.msh
lc = 0.34;
Point(1) = {0, 0, 0, lc};
Point(2) = {1, 0, 0, lc};
Point(3) = {1, 1, 0, lc};
Point(4) = {0, 1, 0, lc};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Curve Loop(1) = {-4, -3, -2, -1};
Plane Surface(1) = {1};
// A free point, not part of the surface: with Mesh.SaveAll its node is in the
// file, and contact2d drops it (no quadrilateral uses it).
Point(5) = {0.5, 2, 0, lc};
Mesh.SaveAll = 1;
Recombine Surface{1};
Physical Curve("bottom") = {1};
Physical Surface("square") = {1};
