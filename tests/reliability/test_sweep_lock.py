"""One sweep folder, one sweep: a second run or --resume on a folder whose sweep is running
stops with one line and exit 2, and the running sweep finishes undisturbed.

Before the lock (issue 16, item 3) a --resume started while the same sweep ran deleted the
running sweep's temporary files and killed it with a traceback, or both computed the same
curves.  Here the first sweep is held at a known phase by the MOUNTFMI_SWEEP_HOLD test hook
(it writes PATH.held and waits for PATH): holding the lock before anything is written,
after its first or second journal entry, before its table, before its figures.  The second
process is started there, then the first is released; its CSV must be byte-identical to an
undisturbed run.  No sleeps decide anything: every wait is for a file or a process.
"""

import os
import signal
import subprocess
import sys
import time

import pytest

import fmu_info

REPO = fmu_info.REPO
ARGS = ["--mount", "series", "--vary", "C=400,1000,2000", "--method", "linearize",
        "--freq", "0.1:100:30:log"]
PLOTS = {"figures"}   # the phases that need figures drawn (the others skip them: faster)
LOCK = ".sweep.lock"


def command(out, *extra):
    return [sys.executable, "-m", "mountfmi", "sweep", *ARGS, "--out", str(out), *extra]


def env(**extra):
    e = dict(os.environ, PYTHONPATH=str(REPO / "python"))
    for k in ("MOUNTFMI_SWEEP_STOP_AFTER", "MOUNTFMI_SWEEP_HOLD"):
        e.pop(k, None)
    e.update(extra)
    return e


def wait_for(path, proc, timeout=90.0):
    t_end = time.monotonic() + timeout
    while not os.path.exists(path):
        if proc.poll() is not None:
            out, err = proc.communicate()
            raise AssertionError(f"the first sweep ended (rc={proc.returncode}) before "
                                 f"reaching its hold point: {err[-1500:]}")
        if time.monotonic() > t_end:
            raise AssertionError(f"{path} did not appear in {timeout} s")
        time.sleep(0.005)


def stray(d):
    return sorted(os.path.relpath(os.path.join(r, f), d) for r, _, fs in os.walk(d)
                  for f in fs if f.endswith(".tmp"))


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    out = tmp_path_factory.mktemp("ref") / "sweep"
    p = subprocess.run(command(out, "--jobs", "1", "--no-plots"), cwd=REPO, env=env(),
                       capture_output=True, text=True, timeout=180)
    assert p.returncode == 0, p.stderr
    return (out / "transmissibility.csv").read_bytes()


#: (phase the first sweep is held at, its --jobs, what the second process runs)
CASES = [("locked", "1", "resume"), ("entry1", "2", "resume"), ("entry2", "1", "fresh"),
         ("figures", "2", "fresh")]


@pytest.mark.parametrize("phase,jobs,second", CASES, ids=["-".join(c) for c in CASES])
def test_second_sweep_on_a_running_folder_gets_one_line_and_exit_2(tmp_path, reference,
                                                                   phase, jobs, second):
    out, gate = tmp_path / "sweep", tmp_path / "go"
    plots = [] if phase in PLOTS else ["--no-plots"]
    first = subprocess.Popen(command(out, "--jobs", jobs, *plots), cwd=REPO,
                             env=env(MOUNTFMI_SWEEP_HOLD=f"{phase}:{gate}"),
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        wait_for(f"{gate}.held", first)
        extra = ["--resume"] if second == "resume" else []
        r = subprocess.run(command(out, "--jobs", "1", *plots, *extra), cwd=REPO, env=env(),
                           capture_output=True, text=True, timeout=120)
        assert r.returncode == 2, (r.returncode, r.stdout, r.stderr)
        assert r.stdout == "" and r.stderr.count("\n") == 1, r.stderr
        assert "is in use by another running sweep" in r.stderr, r.stderr
    finally:
        gate.touch()
        o, e = first.communicate(timeout=180)
    assert first.returncode == 0, e[-2000:]
    assert "sweep: 3 curves (3 run, 0 resumed)" in o, o
    assert (out / "transmissibility.csv").read_bytes() == reference
    assert bool(list(out.glob("*.png"))) == bool(not plots)
    assert not stray(out)


def test_stale_lock_of_a_killed_sweep_does_not_block(tmp_path, reference):
    """SIGKILL of the sweep holding the lock, workers included: --resume goes on at once."""
    out, gate = tmp_path / "sweep", tmp_path / "go"
    first = subprocess.Popen(command(out, "--jobs", "2", "--no-plots"), cwd=REPO,
                             env=env(MOUNTFMI_SWEEP_HOLD=f"entry1:{gate}"),
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                             start_new_session=True)
    wait_for(f"{gate}.held", first)
    os.killpg(first.pid, signal.SIGKILL)
    first.wait()
    assert (out / LOCK).exists()     # left behind, but nobody holds it
    r = subprocess.run(command(out, "--jobs", "1", "--no-plots", "--resume"), cwd=REPO,
                       env=env(), capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert "(2 run, 1 resumed)" in r.stdout, r.stdout
    assert (out / "transmissibility.csv").read_bytes() == reference


def test_in_process_run_on_a_locked_folder_raises_busy(tmp_path):
    from mountfmi import cache, sweep
    tasks = sweep.SweepSpec(["series"], fixed={"C": 900.0}, freq="0.1:100:20:log",
                            method="linearize").tasks()
    out = tmp_path / "sweep"
    out.mkdir()
    holder = subprocess.Popen([sys.executable, "-c", (
        "import sys, time\nfrom mountfmi import cache\n"
        "with cache.locked(sys.argv[1], wait=False):\n"
        "    print('held', flush=True); sys.stdin.read()\n"), str(out / LOCK)],
        env=env(), stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "held"
        with pytest.raises(ValueError, match="in use by another running sweep"):
            sweep.prepare(tasks, out, jobs=1, plots=False, progress=False)
        # a plan made before the other process took the lock: execute refuses it too
        holder.stdin.close()
        holder.wait(timeout=30)
        plan = sweep.prepare(tasks, out, jobs=1, plots=False, progress=False)
        with cache.locked(out / LOCK, wait=False):
            with pytest.raises(sweep.SweepBusyError, match="in use by another running"):
                sweep.execute(plan)
        assert not (out / "sweep.json").exists()
        res = sweep.execute(plan)          # free again: runs
        assert res.n_run == 1
    finally:
        if holder.poll() is None:
            holder.kill()
            holder.wait()


def test_a_forked_child_does_not_keep_the_lock(tmp_path):
    """cache.locked closes a forked child's copy of the lock: a pool worker that outlives
    its killed parent cannot keep the sweep folder locked."""
    import fcntl
    from mountfmi import cache
    path = tmp_path / "x.lock"
    r, w = os.pipe()
    with cache.locked(path, wait=False) as held:
        assert held
        pid = os.fork()
        if pid == 0:                       # the child lives on, past the parent's block
            os.close(w)
            os.read(r, 1)
            os._exit(0)
    try:
        fd = os.open(path, os.O_RDWR)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)   # BlockingIOError if inherited
        finally:
            os.close(fd)
        with cache.locked(path, wait=False) as held:
            assert held
    finally:
        os.close(w)
        os.close(r)
        os.waitpid(pid, 0)
