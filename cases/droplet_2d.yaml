# A free 2D drop released from a square, in zero gravity (PHYSICS 6): the Laplace pressure jump against
# sigma/R and the period of the mode-4 shape oscillation that the square excites against Rayleigh's. The
# Young-Laplace surface-pressure tension model is the default for a drop in vacuum (docs/wettability.md).
kind: droplet
description: Free 2D drop from a square start, nu = 1e-6 m^2/s, sigma = 10.8 mN/m, R = 1 mm
liquid: {name: test liquid (PHYSICS 6), density: 1000.0, viscosity: 1.0e-3, surface_energy: 0.0108}
drop_radius: 1.0e-3
initial_shape: square
numerics:
  dimension: 2
  l0: 5.0e-5
  end_time: 0.03
  output_interval: 0.001
