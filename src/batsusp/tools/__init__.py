"""What is made of sweeps: the bump stop optimiser, calibration, export of a row to a config, the report."""
