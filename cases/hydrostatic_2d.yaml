# Water at rest in an open tank: the pressure must follow rho g (H - z) (PHYSICS 6).
kind: hydrostatic
description: 2D water column of 40 particle spacings at rest; hydrostatic pressure check.
liquid: {name: water, density: 1000.0, viscosity: 1.0e-3, surface_energy: 0.072, source: "PHYSICS 5, Table 1"}
gravity: 9.81
tank_width: 0.02
liquid_depth: 0.04
wall_height: 0.045
numerics:
  dimension: 2
  l0: 1.0e-3
  end_time: 1.0
  output_interval: 0.05
