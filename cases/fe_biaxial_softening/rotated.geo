// Biaxial sample 1 m x 2 m meshed by structured Q8 whose element rows are inclined by
// 30 degrees in the central part (where the band forms): three transfinite patches, the
// middle one a parallelogram with sides at 30 degrees, the other two trapezoids.
h = 1.0 / 12;           // element size along x
t = Tan(30 * Pi / 180);
y0 = 0.25; y1 = 1.75 - t;   // lower and upper inclined lines start at x = 0
Point(1) = {0, 0, 0}; Point(2) = {1, 0, 0};
Point(3) = {1, y0 + t, 0}; Point(4) = {0, y0, 0};
Point(5) = {1, y1 + t, 0}; Point(6) = {0, y1, 0};
Point(7) = {1, 2, 0}; Point(8) = {0, 2, 0};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Line(5) = {3, 5}; Line(6) = {5, 6}; Line(7) = {6, 4};
Line(8) = {5, 7}; Line(9) = {7, 8}; Line(10) = {8, 6};
Curve Loop(1) = {1, 2, 3, 4}; Plane Surface(1) = {1};
Curve Loop(2) = {-3, 5, 6, 7}; Plane Surface(2) = {2};
Curve Loop(3) = {-6, 8, 9, 10}; Plane Surface(3) = {3};
nx = Round(1 / h) + 1;
Transfinite Curve{1, 3, 6, 9} = nx;
// the vertical sides: about h / cos(30) along the inclined rows
Transfinite Curve{5, 7} = Round((y1 - y0) / h) + 1;
Transfinite Curve{2, 4} = Round((y0 + 0.5 * t) / h) + 1;
Transfinite Curve{8, 10} = Round((2 - y1 - 0.5 * t) / h) + 1;
Transfinite Surface{1, 2, 3};
Recombine Surface{1, 2, 3};
Physical Curve("bottom") = {1};
Physical Curve("top") = {9};
Physical Curve("left") = {4, 7, 10};
Physical Curve("right") = {2, 5, 8};
Physical Surface("sample") = {1, 2, 3};
Mesh.ElementOrder = 2;
Mesh.SecondOrderIncomplete = 1;
