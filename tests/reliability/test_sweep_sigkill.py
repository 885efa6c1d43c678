"""A sweep killed with SIGKILL at a random moment, then resumed, equals an uninterrupted one.

Seeded trials kill the sweep (its process group: the parent and its pool workers) at
different moments: during start-up (before sweep.json or the first journal entry), right
after the first journal entry, mid-way (after the 3rd of 5), once the table is written
(before or while the figures are), and at a random fraction of the uninterrupted run
time.  `--resume` must then finish with a CSV byte-identical to the uninterrupted run, no
lost/duplicated rows, the tasks journaled before the kill not rerun, no stray temporary
files in the output folder, and -- where figures are drawn -- every figure of the
uninterrupted run written, a complete PNG (chunk CRCs, IEND last) byte-identical to it.

Two configurations: the serial linearize sweep without figures (fast, many trials) and
the default method, multisine (a time-domain run of the FMUs), on two pool workers with
the figures.
"""

import csv
import os
import random
import signal
import struct
import subprocess
import sys
import time
import zlib
from concurrent.futures import ThreadPoolExecutor

import pytest

import fmu_info

REPO = fmu_info.REPO
BASE = ["--mount", "series", "--vary", "C=400,700,1000,1400,2000", "--freq", "0.1:100:50:log"]
CONFIGS = {
    "linearize-jobs1": BASE + ["--method", "linearize", "--jobs", "1", "--no-plots"],
    "multisine-jobs2-figures": BASE + ["--method", "multisine", "--jobs", "2"],
}
TRIALS = {
    "linearize-jobs1": ["startup", "dir-created", "tmp-file", "first-entry", "mid-way",
                        "random", "random", "random"],
    "multisine-jobs2-figures": ["first-entry", "mid-way", "table", "random"],
}
N_TASKS, N_FREQ = 5, 50
SEED = 20240601


def sweep(out, *extra, popen=False, args=None):
    env = dict(os.environ, PYTHONPATH=str(REPO / "python"))
    env.pop("MOUNTFMI_SWEEP_STOP_AFTER", None)
    env.pop("MOUNTFMI_SWEEP_HOLD", None)
    cmd = [sys.executable, "-m", "mountfmi", "sweep", *(args or CONFIGS["linearize-jobs1"]),
           "--out", str(out), *extra]
    if popen:
        return subprocess.Popen(cmd, cwd=REPO, env=env, stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, start_new_session=True)
    return subprocess.run(cmd, cwd=REPO, env=env, capture_output=True, text=True, timeout=120)


def files(d):
    return sorted(os.path.relpath(os.path.join(r, f), d) for r, _, fs in os.walk(d) for f in fs)


def journal(d):
    j = os.path.join(d, "journal")
    if not os.path.isdir(j):
        return []
    return sorted(f for f in os.listdir(j) if f.endswith(".json") and not f.startswith("."))


LOCK = ".sweep.lock"   # the folder's lock file (mountfmi.sweep.LOCK_FILE): not a stray


def stray(d):
    return [f for f in files(d) if (os.path.basename(f).startswith(".") or f.endswith(".tmp"))
            and f != LOCK]


def png_problem(path):
    """None for a complete PNG: signature, chunks whose lengths and CRC-32s are right,
    IHDR first, IDAT, IEND last and nothing after it; else what is wrong."""
    data = open(path, "rb").read()
    if not data.startswith(b"\x89PNG\r\n\x1a\n"):
        return "no PNG signature"
    pos, kinds = 8, []
    while pos < len(data):
        if pos + 12 > len(data):
            return "cut inside a chunk header at byte %d" % pos
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        crc = data[pos + 8 + n:pos + 12 + n]
        if len(body) != n or len(crc) != 4:
            return "chunk %r cut short" % kind
        if zlib.crc32(kind + body) != struct.unpack(">I", crc)[0]:
            return "chunk %r has a bad CRC" % kind
        kinds.append(kind)
        pos += 12 + n
        if kind == b"IEND":
            break
    if not kinds or kinds[0] != b"IHDR" or b"IDAT" not in kinds or kinds[-1] != b"IEND":
        return "chunks %r" % kinds[:5]
    if pos != len(data):
        return "%d bytes after IEND" % (len(data) - pos)
    return None


def pngs(d):
    return sorted(f for f in os.listdir(d) if f.endswith(".png"))


@pytest.fixture(scope="module", params=sorted(CONFIGS))
def reference(request, tmp_path_factory):
    args = CONFIGS[request.param]
    out = tmp_path_factory.mktemp("ref") / "sweep"
    t0 = time.monotonic()
    p = sweep(out, args=args)
    elapsed = time.monotonic() - t0
    assert p.returncode == 0, p.stderr
    figures = {f: (out / f).read_bytes() for f in pngs(out)}
    assert ("--no-plots" in args) == (not figures)
    assert all(png_problem(out / f) is None for f in figures)
    return {"dir": out, "csv": (out / "transmissibility.csv").read_bytes(),
            "files": files(out), "elapsed": elapsed, "figures": figures, "args": args,
            "config": request.param}


def kill_when(proc, out, cond, deadline):
    """SIGKILLs proc as soon as cond(out) holds (or at the deadline); True if killed alive."""
    t_end = time.monotonic() + deadline
    while time.monotonic() < t_end and proc.poll() is None:
        if cond(out):
            break
        time.sleep(0.002)
    alive = proc.poll() is None
    if alive:
        os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    proc.stdout.close()
    proc.stderr.close()
    return alive


def trial(name, out, reference, rng):
    args = reference["args"]
    proc = sweep(out, popen=True, args=args)
    if name == "startup":
        t = rng.uniform(0.05, 0.8)
        cond = lambda d, t0=time.monotonic(): time.monotonic() - t0 >= t
    elif name == "dir-created":   # as soon as the folder exists: sweep.json may be missing
        cond = lambda d: os.path.isdir(d)
    elif name == "tmp-file":      # while any atomic write is in progress
        cond = lambda d: os.path.isdir(d) and bool(stray(d))
    elif name == "first-entry":
        cond = lambda d: len(journal(d)) >= 1
    elif name == "mid-way":
        cond = lambda d: len(journal(d)) >= 3
    elif name == "table":         # the table is there: the figures are being drawn
        cond = lambda d: os.path.exists(os.path.join(d, "transmissibility.csv"))
    else:   # a random moment of the work phase (which starts when the folder appears)
        t = rng.uniform(0.0, 0.25 if "--no-plots" in args else 2.5)
        seen = []

        def cond(d):
            if not seen and os.path.isdir(d):
                seen.append(time.monotonic())
            return bool(seen) and time.monotonic() - seen[0] >= t
    killed = kill_when(proc, out, cond, 60)
    done_before = journal(out)
    left = stray(out) if os.path.isdir(out) else []
    if os.path.exists(out):
        # a folder killed before its definition was written holds no results, and
        # --resume starts such a sweep afresh
        r, how = sweep(out, "--resume", args=args), "--resume"
    else:
        # killed before the folder was created: --resume refuses a missing folder
        # (exit 2, bad input), the sweep is simply started again
        r, how = sweep(out, args=args), "fresh"
    return {"name": name, "killed": killed, "done_before": done_before, "resume": r,
            "out": out, "how": how, "left": left}


def test_sigkill_then_resume_equals_uninterrupted(reference, tmp_path):
    rng = random.Random(SEED)
    names = TRIALS[reference["config"]]
    seeds = [rng.randrange(2**32) for _ in names]
    with ThreadPoolExecutor(max_workers=2) as ex:
        results = list(ex.map(lambda a: trial(a[0], tmp_path / ("t%d-%s" % (a[2], a[0])),
                                              reference, random.Random(a[1])),
                              zip(names, seeds, range(len(names)))))
    problems = []
    for res in results:
        tag = "%s (killed=%s, journaled before=%d, temp files left=%s, then %s)" % (
            res["name"], res["killed"], len(res["done_before"]), res["left"], res["how"])
        r, out = res["resume"], res["out"]
        if r is None:
            continue
        if r.returncode != 0:
            problems.append("%s: --resume failed rc=%s: %s" % (tag, r.returncode, r.stderr[-500:]))
            continue
        data = (out / "transmissibility.csv").read_bytes()
        rows = list(csv.reader(data.decode().splitlines()))[1:]
        if len(rows) != N_TASKS * N_FREQ or len({tuple(x) for x in rows}) != len(rows):
            problems.append("%s: %d rows, %d distinct" % (tag, len(rows),
                                                          len({tuple(x) for x in rows})))
        if data != reference["csv"]:
            problems.append("%s: CSV differs from the uninterrupted run" % tag)
        if files(out) != reference["files"]:
            problems.append("%s: files %s != %s" % (tag, files(out), reference["files"]))
        for f, want in reference["figures"].items():
            if not (out / f).is_file():
                problems.append("%s: figure %s not written" % (tag, f))
            elif png_problem(out / f) is not None:
                problems.append("%s: figure %s: %s" % (tag, f, png_problem(out / f)))
            elif (out / f).read_bytes() != want:
                problems.append("%s: figure %s differs from the uninterrupted run" % (tag, f))
        if res["done_before"] and "%d resumed" % len(res["done_before"]) not in r.stdout:
            problems.append("%s: expected %d resumed tasks: %s"
                            % (tag, len(res["done_before"]), r.stdout.strip()))
    print("\n%s:\n" % reference["config"] + "\n".join("%s killed=%s journaled=%d left=%s %s: %s" % (
        x["name"], x["killed"], len(x["done_before"]), x["left"], x["how"],
        x["resume"].stdout.strip()[:60] if x["resume"] else "")
        for x in results))
    assert not problems, "\n".join(problems)
    judged = [x for x in results if x["resume"] is not None]
    assert len(judged) == len(names)
    if "startup" in names:
        assert any(x["killed"] and not x["done_before"] for x in judged)   # before 1st entry
    assert any(x["killed"] and 0 < len(x["done_before"]) < N_TASKS for x in judged)
    if reference["figures"]:    # killed after the table, while the figures were drawn
        assert any(x["killed"] and x["name"] == "table" for x in judged)


# Regression for a finding of this suite: a sweep SIGKILLed after creating --out but
# before sweep.json was in place left a folder with only an empty journal/ (and maybe a
# .sweep.json.*.tmp) that neither --resume nor a fresh run accepted.
@pytest.mark.parametrize("leftover", ["journal-dir", "manifest-tmp"])
def test_resume_of_sweep_killed_before_its_manifest(tmp_path, leftover):
    out = tmp_path / "sweep"
    (out / "journal").mkdir(parents=True)   # what such a kill leaves behind
    if leftover == "manifest-tmp":
        (out / ".sweep.json.k1ll3d.tmp").write_text('{"tasks": [')
    r = sweep(out, "--resume")
    if r.returncode != 0:
        r = sweep(out)      # not resumable: is it at least restartable?
    assert r.returncode == 0, r.stderr
    assert not stray(out)
