"""The one exception that bad input raises."""


class InputError(ValueError):
    """Bad physical or dimensionless input; the message names the parameter."""
