"""Measurements that turn particles into the answers of a case (DESIGN: engine/observe)."""
from engine.observe.probes import PROBES, probe_for

__all__ = ["PROBES", "probe_for"]
