"""Python tooling for the KaplanHydro Modelica library."""
