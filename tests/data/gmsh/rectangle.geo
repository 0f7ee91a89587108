// A 2 x 1 rectangle meshed with recombined (quadrilateral) elements.
// Regenerate:  gmsh -2 -format msh41 rectangle.geo -o rectangle.msh
//              gmsh -2 -format msh41 -bin rectangle.geo -o rectangle_binary.msh
lc = 0.25;
Point(1) = {0, 0, 0, lc};
Point(2) = {2, 0, 0, lc};
Point(3) = {2, 1, 0, lc};
Point(4) = {0, 1, 0, lc};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Recombine Surface{1};
Mesh.ElementOrder = 1;
Physical Curve("bottom") = {1};
Physical Curve("top") = {3};
Physical Curve(7) = {4};        // unnamed: read as "physical curve 7"
Physical Point("corner") = {1};
Physical Surface("body") = {1};
