"""Integrators that any model can use: the compiled RODAS core."""
