# Tate's-law check (issue 4; PHYSICS 6, pendant drop): the paper's liquid and tube, a drop growing from the
# catheter's tip by injection until it falls. The ambient is air-like (reduced gravity at almost full weight),
# so that the drop is small: Tate's ideal volume is 2.9e-9 m^3 at the paper's 10.8 mN/m, which puts
# x = r/V^(1/3) = 0.35-0.40 inside Harkins & Brown's fitted range (0.3-1.2; a drop in water, 1.9e-8 m^3, has
# x = 0.19) and keeps a run to minutes on 2 cores. The flow rate, 4.4e-10 m^3/s (22 mm/s / 10 in the bore), keeps
# the capillary number at 0.15, so that the drop grows slowly against its tension as Tate's law assumes; at ten
# times the rate the liquid leaves the bore as a thread. benchmarks/tate.py runs it at three tensions (all three
# energies scaled together, so Young's angle stays 26 deg, and the flow rate with the square of the tension)
# against Tate's law with the Harkins-Brown correction (docs/catheter.md, "Tate's law").
kind: catheter_injection
description: Tate's-law check, SCR780 from the PTFE tube into an air-like ambient, one drop grown by injection.
liquid: scr780
ambient: {name: air-like ambient, density: 1.2, viscosity: 1.8e-5, surface_energy: 0.0,
          source: "Air at 20 degC (handbook): only its density enters, as buoyancy (reduced gravity)"}
interfacial_tension: 10.8e-3
solid: ptfe_catheter
solid_liquid_energy: 0.8e-3
tube: {inner_diameter: 0.5e-3, outer_diameter: 1.0e-3, length: 3.0e-3}
injection: {flow_rate: 4.4e-10}
stop_after_drops: 1
domain_width: 6.0e-3
depth_below_tip: 8.0e-3
numerics:
  dimension: 3
  l0: 1.6667e-4
  end_time: 12.0
  output_interval: 0.05
  time_step: {viscous_capillary: 0.1}
