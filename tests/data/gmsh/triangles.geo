// A unit square meshed with triangles (not recombined): contact2d refuses it.
// Regenerate:  gmsh -2 -format msh41 triangles.geo -o triangles.msh
//              gmsh -2 -format msh41 -order 2 -setnumber Mesh.RecombineAll 1 triangles.geo -o quad9.msh
lc = 0.5;
Point(1) = {0, 0, 0, lc};
Point(2) = {1, 0, 0, lc};
Point(3) = {1, 1, 0, lc};
Point(4) = {0, 1, 0, lc};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Physical Surface("square") = {1};
