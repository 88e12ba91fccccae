# Collapse of a water column (Koshizuka & Oka 1996 geometry); surge front against Martin & Moyce 1952.
kind: dam_break
description: 2D dam break, column L = 0.146 m x 2L in a 4L tank; leading-edge position over time.
liquid: {name: water, density: 1000.0, viscosity: 1.0e-3, surface_energy: 0.072, source: "PHYSICS 5, Table 1"}
gravity: 9.81
column_width: 0.146
column_height: 0.292
tank_width: 0.584
tank_height: 0.35
numerics:
  dimension: 2
  l0: 0.004
  end_time: 0.25
  output_interval: 0.01
