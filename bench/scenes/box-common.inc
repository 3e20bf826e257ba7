# The walls and the light of the equal-error benchmark boxes: diffuse walls and an F11
# (triband fluorescent) panel just below the ceiling.
MakeNamedMaterial "white" "string type" "diffuse" "rgb reflectance" [ 0.73 0.73 0.73 ]
MakeNamedMaterial "red"   "string type" "diffuse" "rgb reflectance" [ 0.63 0.065 0.05 ]
MakeNamedMaterial "green" "string type" "diffuse" "rgb reflectance" [ 0.14 0.45 0.091 ]
AttributeBegin
  AreaLightSource "diffuse" "spectrum L" "stdillum-F11" "float scale" [ 8 ]
  NamedMaterial "white"
  Shape "trianglemesh" "integer indices" [ 0 1 2  0 2 3 ]
    "point3 P" [ -0.3 1.98 -0.3   0.3 1.98 -0.3   0.3 1.98 0.3   -0.3 1.98 0.3 ]
AttributeEnd
NamedMaterial "white"
Shape "trianglemesh" "integer indices" [ 0 1 2  0 2 3 ] "point3 P" [ -1 0 -1   -1 0 1   1 0 1   1 0 -1 ]
Shape "trianglemesh" "integer indices" [ 0 1 2  0 2 3 ] "point3 P" [ -1 2 -1   1 2 -1   1 2 1   -1 2 1 ]
Shape "trianglemesh" "integer indices" [ 0 1 2  0 2 3 ] "point3 P" [ -1 0 -1   1 0 -1   1 2 -1   -1 2 -1 ]
NamedMaterial "red"
Shape "trianglemesh" "integer indices" [ 0 1 2  0 2 3 ] "point3 P" [ -1 0 -1   -1 2 -1   -1 2 1   -1 0 1 ]
NamedMaterial "green"
Shape "trianglemesh" "integer indices" [ 0 1 2  0 2 3 ] "point3 P" [ 1 0 -1   1 0 1   1 2 1   1 2 -1 ]
