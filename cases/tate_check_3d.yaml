# Tate's-law check (issue 4; PHYSICS 6, pendant drop): the paper's liquid and tube, a drop growing from the
# catheter's tip by injection until it falls. The ambient is air-like (reduced gravity at almost full weight),
# so that the drop is small: about 3e-9 m^3 at the paper's 10.8 mN/m, which puts x = r/V^(1/3) = 0.40 inside
# Harkins & Brown's fitted range (0.3-1.2; a drop in water, 1.9e-8 m^3, has x = 0.19) and keeps a run to a few
# minutes on 2 cores. benchmarks/tate.py runs it at three tensions (all three energies scaled together, so
# Young's angle stays 26 deg) against Tate's law with the Harkins-Brown correction, and with one setting
# changed at a time (flow rate, viscosity, wetting, spacing, time step). At this flow rate (capillary number
# 1.5) the liquid leaves the bore as a thread, and the volume follows the time step (docs/catheter.md,
# "Tate's law"): a measurement of the engine, not a converged answer.
kind: catheter_injection
description: Tate's-law check, SCR780 from the PTFE tube into an air-like ambient, one drop grown by injection.
liquid: scr780
ambient: {name: air-like ambient, density: 1.2, viscosity: 1.8e-5, surface_energy: 0.0,
          source: "Air at 20 degC (handbook): only its density enters, as buoyancy (reduced gravity)"}
interfacial_tension: 10.8e-3
solid: ptfe_catheter
solid_liquid_energy: 0.8e-3
tube: {inner_diameter: 0.5e-3, outer_diameter: 1.0e-3, length: 3.0e-3}
injection: {flow_rate: 4.4e-9}
stop_after_drops: 1
domain_width: 6.0e-3
depth_below_tip: 8.0e-3
numerics:
  dimension: 3
  l0: 1.6667e-4
  end_time: 3.0
  output_interval: 0.02
  time_step: {viscous_capillary: 0.1}
