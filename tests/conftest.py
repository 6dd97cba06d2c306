"""Shared test settings: hypothesis without per-example deadlines (the machine is shared, timings vary)."""

from hypothesis import HealthCheck, settings

settings.register_profile("fsmc", deadline=None, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile("fsmc")
