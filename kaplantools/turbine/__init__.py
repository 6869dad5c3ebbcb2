"""Kaplan unit data: the reference unit, the default hill chart, the on-cam table, their Modelica records."""
