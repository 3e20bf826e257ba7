# The box of the paper's experiment scenes (Watanabe et al., Figs. 10, 12, 15, 17): coloured
# diffuse walls, so that the surfaces' spectral reflectance matters to the roulette.
MakeNamedMaterial "white" "string type" "diffuse" "spectrum reflectance" [ 380 0.55 480 0.75 580 0.8 680 0.75 780 0.7 ]
MakeNamedMaterial "red"   "string type" "diffuse" "spectrum reflectance" [ 380 0.05 560 0.06 600 0.6 650 0.85 780 0.9 ]
MakeNamedMaterial "blue"  "string type" "diffuse" "spectrum reflectance" [ 380 0.5 450 0.7 500 0.4 550 0.08 780 0.05 ]
NamedMaterial "white"
Shape "trianglemesh" "integer indices" [ 0 1 2  0 2 3 ] "point3 P" [ -1 0 -1   -1 0 1   1 0 1   1 0 -1 ]
Shape "trianglemesh" "integer indices" [ 0 1 2  0 2 3 ] "point3 P" [ -1 2 -1   1 2 -1   1 2 1   -1 2 1 ]
Shape "trianglemesh" "integer indices" [ 0 1 2  0 2 3 ] "point3 P" [ -1 0 -1   1 0 -1   1 2 -1   -1 2 -1 ]
NamedMaterial "red"
Shape "trianglemesh" "integer indices" [ 0 1 2  0 2 3 ] "point3 P" [ -1 0 -1   -1 2 -1   -1 2 1   -1 0 1 ]
NamedMaterial "blue"
Shape "trianglemesh" "integer indices" [ 0 1 2  0 2 3 ] "point3 P" [ 1 0 -1   1 0 1   1 2 1   1 2 -1 ]
