# Bad input fixture: the sphere list is empty.
spheres: []
saturation_min: 0.35
value_min: 0.15
