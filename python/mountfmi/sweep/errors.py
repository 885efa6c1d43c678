"""What can stop a sweep, each with its exit code in `mountfmi.cli`: exit 2 for what the
user can fix (the folder, the input, the cluster), exit 1 for the computation."""
from __future__ import annotations

__all__ = ["SweepError", "SweepBusyError", "SweepOutputError", "SweepInputError",
           "SweepClusterError"]


class SweepError(Exception):
    """A sweep that ran but could not finish (failed tasks, a broken worker pool)."""


class SweepBusyError(SweepError):
    """The sweep folder is in use: another process holds its lock (CLI: exit 2)."""


class SweepOutputError(SweepError):
    """The output folder cannot be written: full disk, read-only, not a folder (CLI: one
    line, exit 2).  Nothing is left half-written; journaled curves are kept."""


class SweepInputError(SweepError):
    """Every failed task failed on its input: a parameter, an FMU, a method that cannot
    work for that mount (experiment.Unsuitable) -- CLI: one line, exit 2, like the same
    experiment under `run`.  Journaled curves are kept."""


class SweepClusterError(SweepError):
    """The Dask cluster went away mid-sweep: the scheduler connection was lost, or no
    worker was left for NO_WORKER_TIMEOUT_ENV seconds (CLI: one line, exit 2: the
    environment, not the computation).  Journaled curves are kept for --resume."""
