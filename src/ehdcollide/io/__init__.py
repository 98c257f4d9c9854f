"""Input and output: physical units and the material library (pint only here), plotting."""
