"""Blade-element aerodynamics: the wing's elements and Eqs 1-2, 13-16 (blade_element), the
aerofoil polars (coefficients) and the fused cycle kernel summing them over the span."""

__all__ = ["blade_element", "coefficients", "kernel"]
