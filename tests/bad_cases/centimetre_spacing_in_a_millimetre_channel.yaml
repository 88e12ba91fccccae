kind: poiseuille
liquid: {name: SCR780, density: 1180.0, viscosity: 0.742, surface_energy: 0.0108}
channel_width: 1.0e-3
channel_length: 2.0e-3
body_force: 9.8
numerics: {dimension: 2, l0: 1.0e-2, end_time: 0.005, output_interval: 0.001}
