"""Parameter studies through the FMUs: grids, executors (process pool, Dask), resume.

    tasks = article_study()                        # Tables 1 and 2 of the article
    tasks = SweepSpec(mounts=["typeII"], varied={"Kd": [1e3, 1e4]}).tasks()
    res = run_sweep(tasks, out_dir="results/x", jobs=2)      # -> SweepResult

The package follows a sweep from its definition to its table, each part importing only
those above it:

    errors    what can stop a sweep (each with its exit code in mountfmi.cli)
    tasks     what a sweep computes: Task, SweepSpec, article_study, the FMUs a task needs
    worker    one task in one process (run_task), the local process pool
    cluster   the Dask executor: FMUs shipped once a machine, a lost cluster said
    journal   the sweep folder: sweep.json, journal/<key>.json, the lock
    plan      prepare(): every check before work starts, nothing written
    run       execute(), run_sweep(): journal as results arrive, then table, summary,
              figures (mountfmi.report)
    cli       the `sweep` verb

Results are identical whatever the executor, the number of jobs or a resume: every task
is computed independently and the table is assembled in task order.
"""
from __future__ import annotations

from .cli import register_cli, spec_from_args
from .errors import (SweepBusyError, SweepClusterError, SweepError, SweepInputError,
                     SweepOutputError)
from .journal import CHECKSUM, JOURNAL, LOCK_FILE, MANIFEST
from .plan import code_sha256, prepare
from .run import STOP_AFTER_ENV, STOP_EXIT_CODE, SweepResult, execute, run_sweep
from .tasks import (DEFAULT_ASSEMBLY, DEFAULT_FREQ, DEFAULT_METHOD, SweepSpec, Task,
                    article_study, default_fmu_dir, parse_assignment, parse_values,
                    required_fmus, task_fmi)
from .worker import run_task

__all__ = ["DEFAULT_METHOD", "DEFAULT_ASSEMBLY", "DEFAULT_FREQ", "Task", "SweepSpec",
           "SweepResult", "SweepError", "SweepBusyError", "SweepOutputError",
           "SweepClusterError", "SweepInputError", "article_study", "run_sweep", "prepare",
           "execute", "run_task", "required_fmus", "default_fmu_dir", "task_fmi",
           "code_sha256", "parse_values", "parse_assignment", "register_cli",
           "spec_from_args", "STOP_AFTER_ENV", "STOP_EXIT_CODE", "MANIFEST", "JOURNAL",
           "LOCK_FILE", "CHECKSUM"]
