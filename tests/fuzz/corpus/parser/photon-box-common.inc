# The walls of the photon-mapping test box (included by photon-*.pbrt).
MakeNamedMaterial "white" "string type" "diffuse" "rgb reflectance" [ 0.73 0.73 0.73 ]
MakeNamedMaterial "red"   "string type" "diffuse" "rgb reflectance" [ 0.63 0.065 0.05 ]
MakeNamedMaterial "green" "string type" "diffuse" "rgb reflectance" [ 0.14 0.45 0.091 ]
NamedMaterial "white"
Shape "trianglemesh" "integer indices" [ 0 1 2  0 2 3 ] "point3 P" [ -1 0 -1   -1 0 1   1 0 1   1 0 -1 ]
Shape "trianglemesh" "integer indices" [ 0 1 2  0 2 3 ] "point3 P" [ -1 2 -1   1 2 -1   1 2 1   -1 2 1 ]
Shape "trianglemesh" "integer indices" [ 0 1 2  0 2 3 ] "point3 P" [ -1 0 -1   1 0 -1   1 2 -1   -1 2 -1 ]
NamedMaterial "red"
Shape "trianglemesh" "integer indices" [ 0 1 2  0 2 3 ] "point3 P" [ -1 0 -1   -1 2 -1   -1 2 1   -1 0 1 ]
NamedMaterial "green"
Shape "trianglemesh" "integer indices" [ 0 1 2  0 2 3 ] "point3 P" [ 1 0 -1   1 0 1   1 2 1   1 2 -1 ]
