"""The errors of a co-simulation run, apart so that the master and its units
(mountfmi.cosim.units) both raise them without importing each other."""
from __future__ import annotations

from ..fmu import FMUError

__all__ = ["CosimError", "CosimInputError"]


class CosimError(RuntimeError):
    """An FMI call failed during co-simulation."""

    def __init__(self, component: str, call: str, time: float, message: str, status=None):
        self.component, self.call, self.time, self.fmu_message = component, call, time, message
        self.status = status
        st = f" with status {status}" if status is not None else ""
        super().__init__(f"{component}: {call} failed{st} at t = {time:.17g}: {message}")

    def __reduce__(self):   # picklable: a sweep's pool and Dask workers send it back
        return (type(self), (self.component, self.call, self.time, self.fmu_message,
                             self.status))


class CosimInputError(CosimError, FMUError):
    """An FMU that cannot be instantiated, or a parameter it refuses, before the first
    step: the input is at fault, as for the direct engine's FMUError (CLI: exit 2)."""
