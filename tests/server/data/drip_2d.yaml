kind: catheter_injection
# A test of the drop-event pipeline, not a validation: water in air, pre-filled above the planar critical
# size (2 sigma/(rho g) = 1.47e-5 m^2) on a tube that water does not wet (Young 106 deg), so the drop falls
# off within a few hundred steps and one detachment event comes quickly. As it goes it leaves two one-particle
# satellites on the tip face (since liquid is kept out of the tube's solid), so the events are two satellites
# and one detachment.
description: water dripping in air (test of the drop events)
liquid: water
ambient: {name: air, density: 1.2, viscosity: 1.8e-5, surface_energy: 0.0}
interfacial_tension: 0.072
solid: ptfe_catheter
solid_liquid_energy: 0.03
tube: {inner_diameter: 0.5e-3, outer_diameter: 1.0e-3, length: 6.0e-3}
injection: {mean_speed: 8.5e-2}
prefill_volume: 1.6e-5
stop_after_drops: 1
domain_width: 1.0e-2
depth_below_tip: 1.5e-2
numerics:
  dimension: 2
  l0: 1.25e-4
  end_time: 0.05
  output_interval: 0.01
