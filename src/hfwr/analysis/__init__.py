"""Analyses over operating points: power x ratio sweeps and their optimum, constant-lift
efficiency (Eq 26), the gain decomposition, and chunked / parallel sweeps."""
