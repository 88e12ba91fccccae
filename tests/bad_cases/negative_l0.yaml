kind: hydrostatic
liquid: {name: water, density: 1000.0, viscosity: 1.0e-3, surface_energy: 0.072}
tank_width: 0.02
liquid_depth: 0.04
wall_height: 0.045
numerics: {dimension: 2, l0: -1.0e-3, end_time: 0.1, output_interval: 0.05}
