"""Moved to :mod:`ehdcollide.io.params`; this path is kept for existing scripts."""

from ehdcollide.io.params import FLUIDS, MATERIALS, Fluid, InputError, Material, PhysicalCase, physical_case, quantity

__all__ = ["FLUIDS", "MATERIALS", "Fluid", "InputError", "Material", "PhysicalCase",
           "physical_case", "quantity"]
