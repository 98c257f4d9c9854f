"""Collision models: each module states one model's equations and solves them."""
