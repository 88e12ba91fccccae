kind: dam_break
liquid: {name: water, density: 1000.0, viscosity: 1.0e-3, surface_energy: 0.072, colour: blue}
column_width: 0.146
column_height: 0.292
tank_width: 0.584
tank_height: 0.35
numerics: {dimension: 2, l0: 0.004, end_time: 0.25, output_interval: 0.01}
