# The Koshizuka & Oka column in a narrow 3D tank (coarse: a 3D point for the benchmark).
kind: dam_break
description: 3D dam break, column L = 0.146 m x 2L in a 4L tank 0.04 m deep, l0 = 6 mm.
liquid: {name: water, density: 1000.0, viscosity: 1.0e-3, surface_energy: 0.072, source: "PHYSICS 5, Table 1"}
gravity: 9.81
column_width: 0.146
column_height: 0.292
tank_width: 0.584
tank_height: 0.35
tank_depth: 0.04
numerics:
  dimension: 3
  l0: 0.006
  end_time: 0.25
  output_interval: 0.01
