"""The MuJoCo side: the MJCF model built from a parameter set, the replay of the analytic
joint moments, the simulated decomposition experiments and the validation checks."""
