"""Many collisions over the (St, eps) plane: sweeps, critical Stokes numbers, calibration, figures."""
