# A free 3D drop released as a prolate spheroid (aspect 1.3), in zero gravity (PHYSICS 6): the Laplace pressure
# against 2 sigma/R and the period of its mode-2 oscillation against Lamb's 21.4 ms. The Young-Laplace
# surface-pressure tension model is the default for a drop in vacuum; a cube start (initial_shape: square)
# sheds satellites from its faces at this resolution (docs/wettability.md).
kind: droplet
description: Free 3D drop from a spheroid start, nu = 1e-6 m^2/s, sigma = 10.8 mN/m, R = 1 mm
liquid: {name: test liquid (PHYSICS 6), density: 1000.0, viscosity: 1.0e-3, surface_energy: 0.0108}
drop_radius: 1.0e-3
initial_shape: ellipse
aspect_ratio: 1.3
numerics:
  dimension: 3
  l0: 1.0e-4
  end_time: 0.055
  output_interval: 0.0005
