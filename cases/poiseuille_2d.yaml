# Plane Poiseuille flow of the catheter liquid at the paper's time step: implicit viscosity must hold.
kind: poiseuille
description: SCR780 (0.742 Pa s) between no-slip walls 1 mm apart, driven by 9.8 m/s^2, dt = 5e-5 s.
liquid: {name: SCR780, density: 1180.0, viscosity: 0.742, surface_energy: 0.0108, source: "PHYSICS 5, Tables 1-2"}
channel_width: 1.0e-3
channel_length: 2.0e-3
body_force: 9.8
numerics:
  dimension: 2
  l0: 1.0e-4
  end_time: 5.0e-3
  output_interval: 1.0e-3
  time_step: {policy: fixed, dt: 5.0e-5}
