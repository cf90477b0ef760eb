"""solver: finite-strain confined-layer mechanics (FEniCSx): geometry, materials, mixed u–p
elasticity, J-integral energy release rates. See README.md for the API."""

__version__ = "0.1.0"
