"""Random FMI 2.0 call sequences against every checked-in FMU, executed in subprocesses.

Hypothesis (derandomized: the same sequences on every run) generates FMU-independent
sequences of calls with random arguments: valid and invalid value references, NaN/Inf/
huge values, negative/zero/NaN steps, wrong communication points, calls in the wrong
state, FMU state get/set/serialize (also corrupted), directional derivatives, input
derivatives of order -1..5, status queries, reset, terminate, and legal "sliver"
communication steps (1e-300 .. 1e-13 * max(1, |t|), the float-rounding remainders of an
importer's time arithmetic) after which an ordinary doStep must succeed whenever it
succeeds from the same state without the sliver (fuzz_common.sliver_call).  The sequences are written
as one JSON batch per FMU and executed by `fmi2_worker.py` in a subprocess, so a crash is
a non-zero exit / signal and a hang is a timeout, both pointing at the offending
sequence (saved as a one-sequence reproducer batch).

Reproduce a finding:  python tests/reliability/fmi2_worker.py <repro.json> /tmp/out.json
"""

import json
import math
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

import fmu_info
from fmi2_worker import expand

HERE = os.path.dirname(os.path.abspath(__file__))
WORKER = os.path.join(HERE, "fmi2_worker.py")
N_CS = int(os.environ.get("MOUNTFMI_FUZZ_CS", "700"))   # sequences per FMU, Co-Simulation
N_ME = int(os.environ.get("MOUNTFMI_FUZZ_ME", "500"))   # sequences per FMU, Model Exchange
ME_SUBSET = ["Body", "SeriesMount", "QuarterCarSeries", "QuarterCarTypeIII", "RigSeries",
             "BaseExcitation"]
TIMEOUT = 120.0
STATUS_HIST = {}   # (fmu, cs|me, call, status) -> count, for coverage reporting

# ---- strategies ------------------------------------------------------------------------

SPECIAL = [math.nan, math.inf, -math.inf, 1e308, -1e308, 1e300, 5e-324, -0.0, 0.0, 1e-300,
           1.7976931348623157e308]
real = st.one_of(st.floats(-1e4, 1e4, allow_nan=False), st.sampled_from(SPECIAL),
                 st.floats(allow_nan=True, allow_infinity=True))
positive = st.one_of(st.floats(1e-6, 1e4), st.sampled_from([1.0, 250.0, 16000.0, 1000.0]))
value_for_set = st.one_of(positive, real)
vr = st.one_of(st.tuples(st.just("v"), st.integers(0, 200)),
               st.tuples(st.just("x"), st.sampled_from([-1, 2**31 - 1, 2**32 - 1, 140, 1000,
                                                         99, 200, 300])))
vr_list = st.lists(vr, min_size=0, max_size=6)
step = st.one_of(st.floats(1e-4, 0.1), st.sampled_from([0.0, -0.01, -1e300, math.nan, math.inf,
                                                        1e300, 1e-300, 5e-324, 10.0, 1e3]),
                 st.floats(-1.0, 1.0))
when = st.one_of(st.none(), st.none(), st.none(), real)   # None = the current time
#: a legal sliver of a communication step, relative to max(1, |t|): 1e-300 .. 1e-13,
#: log-uniform, and the remainders importers really make (1.1e-16 at t = 0.3 ...); then an
#: ordinary step (fuzz_common.sliver_call)
sliver_rel = st.one_of(
    st.sampled_from([1.1e-16, 5.551115123125783e-17, 2.220446049250313e-16, 4.4e-16, 1e-15,
                     9.9e-15, 1e-14, 1e-13, 1e-300]),
    st.builds(lambda m, e: min(m * 10.0 ** e, 1e-13), st.floats(1.0, 9.99),
              st.integers(-300, -14)))
SLIVER = st.tuples(st.just("sliver"), st.tuples(sliver_rel, st.floats(1e-3, 0.05)))
slot = st.sampled_from([0, 0, 0, 1, 2])
cats = st.lists(st.sampled_from(["logEvents", "logStatusWarning", "logStatusError", "logAll",
                                 "bogus", ""]), max_size=3)
status_kind = st.integers(-1, 6)

#: FMU-state calls with random slots, buffer sizes and corruptions (FMI 2 and 3 alike)
STATE_WILD = [
    st.tuples(st.just("get_fmustate"), st.tuples(slot)),
    st.tuples(st.just("set_fmustate"), st.tuples(slot)),
    st.tuples(st.just("free_fmustate"), st.tuples(slot)),
    st.tuples(st.just("serialized_size"), st.tuples(slot)),
    st.tuples(st.just("serialize"), st.tuples(slot, st.sampled_from([0, 0, 0, -1, -8, 5]))),
    st.tuples(st.just("deserialize"),
              st.tuples(slot, st.sampled_from(["none", "none", "flip", "truncate", "extend"]),
                        st.integers(0, 4000), slot)),
]
#: Model Exchange calls both versions share (states, time, the array getters)
ME_ARRAYS = [
    st.tuples(st.just("completed_integrator_step"), st.tuples(st.integers(0, 1))),
    st.tuples(st.just("set_time"), st.tuples(st.one_of(st.floats(0, 10), real))),
    st.tuples(st.just("set_continuous_states"), st.lists(real, max_size=8)),
    st.tuples(st.sampled_from(["get_derivatives", "get_event_indicators",
                               "get_continuous_states", "get_nominals"]),
              st.tuples(st.sampled_from([0, 0, 0, -1, 1, 3]))),
]

COMMON = [
    st.tuples(st.just("setup_experiment"),
              st.tuples(st.integers(0, 1), real, real, st.integers(0, 1), real)),
    st.tuples(st.just("enter_init"), st.just([])),
    st.tuples(st.just("exit_init"), st.just([])),
    st.tuples(st.just("terminate"), st.just([])),
    st.tuples(st.just("reset"), st.just([])),
    st.tuples(st.just("set_debug_logging"), st.tuples(st.integers(0, 1), cats)),
    st.tuples(st.just("get_real"), vr_list),
    st.tuples(st.just("get_real"), vr_list),
    st.tuples(st.just("set_real"), st.lists(st.tuples(vr, value_for_set), max_size=4)),
    st.tuples(st.just("set_real"), st.lists(st.tuples(vr, value_for_set), max_size=4)),
    st.tuples(st.sampled_from(["get_integer", "get_boolean", "get_string", "set_string"]),
              vr_list),
    st.tuples(st.sampled_from(["set_integer", "set_boolean"]),
              st.lists(st.tuples(vr, st.integers(-2**31, 2**31 - 1)), max_size=3)),
]
COMMON += STATE_WILD + [
    st.tuples(st.just("directional_derivative"),
              st.tuples(vr_list, vr_list, st.lists(real, min_size=1, max_size=3))),
]
CS_ONLY = [
    st.tuples(st.just("do_step"), st.tuples(when, step, st.integers(0, 1))),
    st.tuples(st.just("do_step"), st.tuples(st.none(), step, st.integers(0, 1))),
    st.tuples(st.just("do_step"), st.tuples(st.none(), st.floats(1e-3, 0.05), st.just(1))),
    st.tuples(st.just("set_input_derivatives"),
              st.lists(st.tuples(vr, st.integers(-1, 5), real), max_size=3)),
    st.tuples(st.just("get_output_derivatives"),
              st.lists(st.tuples(vr, st.integers(-1, 5)), max_size=3)),
    st.tuples(st.just("cancel_step"), st.just([])),
    SLIVER,
    st.tuples(st.sampled_from(["get_status", "get_real_status", "get_integer_status",
                               "get_boolean_status", "get_string_status"]),
              st.tuples(status_kind)),
]
ME_ONLY = [
    st.tuples(st.just("enter_event_mode"), st.just([])),
    st.tuples(st.just("new_discrete_states"), st.just([])),
    st.tuples(st.just("enter_ct_mode"), st.just([])),
    st.tuples(st.just("enter_ct_mode"), st.just([])),
] + ME_ARRAYS

good_vr = lambda kinds: st.tuples(st.sampled_from(kinds), st.integers(0, 20))
small = st.floats(-0.05, 0.05)
SANE_COMMON = [
    st.tuples(st.just("get_real"), st.lists(good_vr("vosdi"), min_size=1, max_size=6)),
    st.tuples(st.just("set_real"), st.lists(st.tuples(good_vr("i"), small), min_size=1,
                                            max_size=2)),
    st.tuples(st.just("set_real"), st.lists(st.tuples(good_vr("p"), positive), min_size=1,
                                            max_size=2)),
    st.tuples(st.just("get_fmustate"), st.tuples(st.just(0))),
    st.tuples(st.just("set_fmustate"), st.tuples(st.just(0))),
    st.tuples(st.just("serialize"), st.tuples(st.just(0), st.just(0))),
    st.tuples(st.just("deserialize"), st.tuples(st.just(0), st.just("none"), st.just(0),
                                                st.sampled_from([0, 1]))),
    st.tuples(st.just("directional_derivative"),
              st.tuples(st.lists(good_vr("od"), min_size=1, max_size=4),
                        st.lists(good_vr("is"), min_size=1, max_size=4),
                        st.lists(st.floats(-10, 10), min_size=1, max_size=3))),
]
ROUNDTRIP = st.tuples(st.just("roundtrip"),
                      st.tuples(st.sampled_from(["none", "none", "flip", "truncate", "extend"]),
                                st.integers(0, 4000)))
SANE_COMMON += [ROUNDTRIP] * 2
SANE_CS = [
    st.tuples(st.just("do_step"), st.tuples(st.none(), st.floats(1e-3, 0.05), st.just(1))),
    SLIVER,
    st.tuples(st.just("set_input_derivatives"),
              st.lists(st.tuples(good_vr("i"), st.integers(1, 3), small), min_size=1,
                       max_size=2)),
    st.tuples(st.just("get_output_derivatives"),
              st.lists(st.tuples(good_vr("o"), st.integers(1, 1)), min_size=1, max_size=3)),
]
SANE_ME = [
    st.tuples(st.just("set_time"), st.tuples(st.floats(0, 10))),
    st.tuples(st.just("set_continuous_states_nx"), st.lists(small, min_size=1, max_size=7)),
    st.tuples(st.sampled_from(["get_derivatives", "get_continuous_states"]), st.just([0])),
    st.tuples(st.just("completed_integrator_step"), st.tuples(st.integers(0, 1))),
]

INIT = [["setup_experiment", [1, 1e-8, 0.0, 0, 0.0]], ["enter_init", []], ["exit_init", []]]


def make_sequence(common, cs_only, me_only, sane_common, sane_cs, sane_me, init, ct_prefix,
                  extra=None):
    """A strategy for one sequence of `kind` (1 CS, 0 ME) from the call vocabularies:
    wild and sane calls mixed in random proportions, after an optional initialisation
    prefix (and, for ME, the calls into continuous-time mode)."""
    @st.composite
    def sequence(draw, kind):
        wild = st.one_of(*(common + (cs_only if kind == 1 else me_only)))
        sane = st.one_of(*(sane_common + (sane_cs if kind == 1 else sane_me)))
        mix = draw(st.sampled_from([(1, 0), (3, 1), (1, 1), (1, 3), (0, 1)]))  # wild : sane
        calls = [wild] * mix[0] + [sane] * mix[1]
        head = draw(st.sampled_from(["none", "init", "init", "init_ct"]))
        pre = [] if head == "none" else [list(c) for c in init]
        if head == "init_ct" and kind == 0:
            pre += [list(c) for c in ct_prefix]
        body = draw(st.lists(st.one_of(*calls), min_size=3, max_size=40))
        seq = {"kind": kind, "guid_ok": draw(st.sampled_from([True] * 30 + [False])),
               "logging": draw(st.integers(0, 1)),
               "calls": pre + [[n, json.loads(json.dumps(a))] for n, a in body]}
        if extra is not None:
            seq.update(extra(draw, kind))
        return seq
    return sequence


sequence = make_sequence(COMMON, CS_ONLY, ME_ONLY, SANE_COMMON, SANE_CS, SANE_ME, INIT,
                         [["new_discrete_states", []], ["enter_ct_mode", []]])


def generate(kind, n, seq_strategy=None):
    out = []

    @settings(max_examples=n, derandomize=True, deadline=None, database=None,
              suppress_health_check=list(HealthCheck))
    @given((seq_strategy or sequence)(kind))
    def collect(seq):
        out.append(seq)

    collect()
    return out


# ---- execution -------------------------------------------------------------------------

def run_batch(info, seqs, work, tag, worker=WORKER, hist_out=None):
    """Run one batch in a worker subprocess: (problems, sequences executed); the
    statuses by call go into hist_out (default STATUS_HIST)."""
    hist_out = STATUS_HIST if hist_out is None else hist_out
    batch = os.path.join(work, "%s-%s.json" % (info["name"], tag))
    result = batch + ".result"
    with open(batch, "w") as f:
        json.dump({"so": info["so"], "guid": info["guid"], "model": info["model"],
                   "sequences": seqs}, f)
    problems = []
    try:
        p = subprocess.run([sys.executable, worker, batch, result], capture_output=True,
                           timeout=TIMEOUT, text=True)
        rc, err = p.returncode, p.stderr[-2000:]
    except subprocess.TimeoutExpired:
        rc, err = "timeout", "hang (> %.0f s)" % TIMEOUT
    if rc != 0:
        with open(result + ".progress") as f:
            k = int(f.read().split()[-1])
        repro = batch.replace(".json", "-repro-%d.json" % k)
        with open(repro, "w") as f:
            json.dump({"so": info["so"], "guid": info["guid"], "model": info["model"],
                       "sequences": [seqs[k]]}, f)
        problems.append("%s %s: worker %s at sequence %d; reproducer %s\n%s\n%s" % (
            info["name"], tag, rc, k, repro, json.dumps(seqs[k]), err))
        return problems, k
    with open(result) as f:
        results = json.load(f)
    hist = {}
    for k, r in enumerate(results):
        for (name, _), status in zip(expand(seqs[k]["calls"]), r["statuses"]):
            hist[name, status] = hist.get((name, status), 0) + 1
    hist_out.update({(info["name"], tag) + key: v for key, v in hist.items()})
    for k, r in enumerate(results):
        if r["violations"]:
            problems.append("%s %s seq %d: %s\n  calls: %s\n  messages: %s" % (
                info["name"], tag, k, r["violations"], json.dumps(seqs[k]["calls"]),
                r["messages"][:5]))
    return problems, len(seqs)


@pytest.fixture(scope="module")
def fmus(tmp_path_factory):
    d = tmp_path_factory.mktemp("fmus")
    return {n: fmu_info.extract(n, d) for n in fmu_info.FMI2_FMUS}


def test_random_call_sequences_never_crash_hang_or_misbehave(fmus, tmp_path):
    cs = generate(1, N_CS)
    me = generate(0, N_ME)
    me_fmus = [n for n in ME_SUBSET if n in fmus]   # all of them, but for MOUNTFMI_FUZZ_FMU_DIR
    jobs = [(fmus[n], cs, "cs") for n in fmus] + [(fmus[n], me, "me") for n in me_fmus]
    with ThreadPoolExecutor(max_workers=2) as ex:
        results = list(ex.map(lambda j: run_batch(j[0], j[1], str(tmp_path), j[2]), jobs))
    problems = [p for ps, _ in results for p in ps]
    executed = sum(n for _, n in results)
    n_calls = sum(len(expand(s["calls"])) for _, seqs, _ in jobs for s in seqs)
    print("\nexecuted %d sequences (%d calls) on %d FMU batches"
          % (executed, n_calls, len(jobs)))
    total = {}
    for (_, _, name, status), v in STATUS_HIST.items():
        total.setdefault(name, [0] * 4)[status if status in range(4) else 3] += v
    print("calls by status [OK, Warning, Discard, Error]:")
    for name in sorted(total):
        print("  %-26s %s" % (name, total[name]))
    assert not problems, "\n\n".join(problems[:20]) + "\n(%d problems)" % len(problems)
    assert executed >= min(10000, len(cs) * len(fmus) + len(me) * len(me_fmus))
    # legal slivers followed by a step that succeeded: the oracle was in play (measured
    # with the defaults: about 29 a FMU)
    assert total["sliver"][0] >= 20 * len(fmus), total["sliver"]
