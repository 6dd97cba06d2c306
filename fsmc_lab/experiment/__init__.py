"""Experiments — one job, its validation, sweeps and their workers, run directories as Hydra callbacks,
progress and gain tuning. It may import the run store, the config layer and the core, never the report
engine or the CLI."""
