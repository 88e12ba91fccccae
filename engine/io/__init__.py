"""Result files (results.py), checkpoints (checkpoint.py) and the JSON form of figures."""
import math


def json_ready(value):
    """``value`` as strict JSON: numpy arrays and scalars as lists and numbers, bytes as text, and a figure
    that could not be measured (NaN or infinite) as None, as the API and ``--json`` report it."""
    if hasattr(value, "tolist"):
        value = value.tolist()
    if isinstance(value, bytes):
        return value.decode()
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {key: json_ready(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_ready(item) for item in value]
    return value
