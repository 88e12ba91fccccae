"""The shipped case files (YAML): the examples users start from, listed by the service under their stem."""

# The quick preview's scene (catheter_preview_3d.yaml) as it was until its drop grew: the pair potential and a
# pre-fill of 3.5e-8 m^3, above the critical volume, which falls off after about 200 steps. The catheter benchmark
# measures a drop's cost with it and the viewer's tests follow its drop event live (docs/catheter.md).
FALLING_PREFILL = {"tension_model": "potential", "prefill_volume": 3.5e-8, "numerics.end_time": 0.3,
                   "numerics.output_interval": 0.01}
