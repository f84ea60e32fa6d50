// Square [-2,2]^2 with a circular hole of radius 0.5; quads by recombination.
// Written with every element (points too) and parametric node coordinates, to exercise the reader.
Mesh.SaveAll = 1;
Mesh.SaveParametric = 1;
lc = 0.5;
Point(1) = {-2, -2, 0, lc};
Point(2) = {2, -2, 0, lc};
Point(3) = {2, 2, 0, lc};
Point(4) = {-2, 2, 0, lc};
Point(5) = {0, 0, 0, lc};
Point(6) = {0.5, 0, 0, lc / 2};
Point(7) = {-0.5, 0, 0, lc / 2};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Circle(5) = {6, 5, 7};
Circle(6) = {7, 5, 6};
Curve Loop(1) = {1, 2, 3, 4};
Curve Loop(2) = {5, 6};
Plane Surface(1) = {1, 2};
Recombine Surface{1};
Physical Curve("farfield") = {1, 2, 3};
Physical Curve(7) = {4};
Physical Curve("wall") = {5, 6};
