// Biaxial sample 1 m x 2 m, unstructured Q8 (Frontal-Delaunay, recombined to quads by the Blossom algorithm).
h = 1.0 / 12;
Point(1) = {0, 0, 0, h}; Point(2) = {1, 0, 0, h}; Point(3) = {1, 2, 0, h}; Point(4) = {0, 2, 0, h};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4}; Plane Surface(1) = {1};
Recombine Surface{1};
Mesh.Algorithm = 6;
Mesh.RecombinationAlgorithm = 2;
Physical Curve("bottom") = {1};
Physical Curve("right") = {2};
Physical Curve("top") = {3};
Physical Curve("left") = {4};
Physical Surface("sample") = {1};
Mesh.ElementOrder = 2;
Mesh.SecondOrderIncomplete = 1;
