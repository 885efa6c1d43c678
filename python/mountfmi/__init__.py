"""MountFMI: Modelica/FMI co-simulation components for vehicle suspension mounts.

`__version__` is the project's one version string: the wheel's metadata (pyproject reads
it), `python -m mountfmi --version`, the Modelica library's `version` annotation (a test
checks they agree), every FMU's modelDescription and the SSP files take it from here.
"""
__version__ = "1.0.0"
