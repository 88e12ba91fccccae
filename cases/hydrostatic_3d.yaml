# Water at rest in a small open box, 3D: the short 3D hydrostatic check.
kind: hydrostatic
description: 3D water column of 30 particle spacings in a 10 x 10 spacing box.
liquid: {name: water, density: 1000.0, viscosity: 1.0e-3, surface_energy: 0.072, source: "PHYSICS 5, Table 1"}
gravity: 9.81
tank_width: 0.01
liquid_depth: 0.03
wall_height: 0.032
numerics:
  dimension: 3
  l0: 1.0e-3
  end_time: 0.3
  output_interval: 0.05
