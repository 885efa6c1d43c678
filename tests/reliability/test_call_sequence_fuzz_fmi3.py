"""Random FMI 3.0 call sequences against every checked-in FMI 3 FMU (fmus/fmi3/), in
subprocesses: the FMI 3 sibling of test_call_sequence_fuzz.py, with the same kinds of
arguments (invalid value references, NaN/Inf/huge values, bad steps and communication
points, calls in the wrong state, corrupted serialized states) plus what FMI 3 adds:
nValues that do not match, adjoint derivatives, Step/Event/Configuration Mode calls,
the counts, the Int32/Boolean/String/Binary accessors on Float64-only models.

Reproduce a finding:  python tests/reliability/fmi3_worker.py <repro.json> /tmp/out.json
"""

import json
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

import fmu_info
from fmi3_worker import expand
from test_call_sequence_fuzz import (cats, good_vr, positive, real, slot, small, step,
                                     value_for_set, vr, vr_list, when)

HERE = os.path.dirname(os.path.abspath(__file__))
WORKER = os.path.join(HERE, "fmi3_worker.py")
N_CS = int(os.environ.get("MOUNTFMI_FUZZ3_CS", "600"))   # sequences per FMU, Co-Simulation
N_ME = int(os.environ.get("MOUNTFMI_FUZZ3_ME", "500"))   # sequences per FMU, Model Exchange
ME_SUBSET = ["Body", "SeriesMount", "QuarterCarSeries", "QuarterCarTypeIII", "RigSeries",
             "BaseExcitation"]
TIMEOUT = 120.0

pytestmark = pytest.mark.skipif(not fmu_info.FMI3_FMUS, reason="no fmus/fmi3")

delta = st.sampled_from([0, 0, 0, 0, -1, 1, 5])   # nValues - nvr
flag = st.booleans()

COMMON = [
    st.tuples(st.just("enter_init"), st.tuples(flag, real, real, flag, real)),
    st.tuples(st.just("exit_init"), st.just([])),
    st.tuples(st.just("terminate"), st.just([])),
    st.tuples(st.just("reset"), st.just([])),
    st.tuples(st.just("set_debug_logging"), st.tuples(st.integers(0, 1), cats)),
    st.tuples(st.just("get_float64"), st.tuples(vr_list, delta)),
    st.tuples(st.just("set_float64"),
              st.tuples(st.lists(st.tuples(vr, value_for_set), max_size=4), delta)),
    st.tuples(st.sampled_from(["get_int32", "get_boolean", "get_string", "get_binary"]),
              vr_list),
    st.tuples(st.sampled_from(["set_int32", "set_boolean", "set_string"]),
              st.lists(st.tuples(vr, st.integers(-2**31, 2**31 - 1)), max_size=3)),
    st.tuples(st.just("get_variable_dependencies"), st.tuples(vr)),
    st.tuples(st.just("get_fmustate"), st.tuples(slot)),
    st.tuples(st.just("set_fmustate"), st.tuples(slot)),
    st.tuples(st.just("free_fmustate"), st.tuples(slot)),
    st.tuples(st.just("serialized_size"), st.tuples(slot)),
    st.tuples(st.just("serialize"), st.tuples(slot, st.sampled_from([0, 0, 0, -1, -8, 5]))),
    st.tuples(st.just("deserialize"),
              st.tuples(slot, st.sampled_from(["none", "none", "flip", "truncate", "extend"]),
                        st.integers(0, 4000), slot)),
    st.tuples(st.sampled_from(["directional_derivative", "adjoint_derivative"]),
              st.tuples(vr_list, vr_list, st.lists(real, min_size=1, max_size=3))),
    st.tuples(st.just("get_number_of"), st.tuples(st.integers(0, 1))),
    st.tuples(st.sampled_from(["enter_configuration_mode", "exit_configuration_mode",
                               "evaluate_discrete_states", "enter_event_mode",
                               "update_discrete_states"]), st.just([])),
]
CS_ONLY = [
    st.tuples(st.just("do_step"), st.tuples(when, step, st.integers(0, 1))),
    st.tuples(st.just("do_step"), st.tuples(st.none(), step, st.integers(0, 1))),
    st.tuples(st.just("do_step"), st.tuples(st.none(), st.floats(1e-3, 0.05), st.just(1))),
    st.tuples(st.just("get_output_derivatives"),
              st.lists(st.tuples(vr, st.integers(-1, 5)), max_size=3)),
    st.tuples(st.just("enter_step_mode"), st.just([])),
]
ME_ONLY = [
    st.tuples(st.just("enter_ct_mode"), st.just([])),
    st.tuples(st.just("enter_ct_mode"), st.just([])),
    st.tuples(st.just("completed_integrator_step"), st.tuples(st.integers(0, 1))),
    st.tuples(st.just("set_time"), st.tuples(st.one_of(st.floats(0, 10), real))),
    st.tuples(st.just("set_continuous_states"), st.lists(real, max_size=8)),
    st.tuples(st.sampled_from(["get_derivatives", "get_event_indicators",
                               "get_continuous_states", "get_nominals"]),
              st.tuples(st.sampled_from([0, 0, 0, -1, 1, 3]))),
]
SANE_COMMON = [
    st.tuples(st.just("get_float64"),
              st.tuples(st.lists(good_vr("vosdi"), min_size=1, max_size=6), st.just(0))),
    st.tuples(st.just("set_float64"),
              st.tuples(st.lists(st.tuples(good_vr("i"), small), min_size=1, max_size=2),
                        st.just(0))),
    st.tuples(st.just("set_float64"),
              st.tuples(st.lists(st.tuples(good_vr("p"), positive), min_size=1, max_size=2),
                        st.just(0))),
    st.tuples(st.just("get_fmustate"), st.tuples(st.just(0))),
    st.tuples(st.just("set_fmustate"), st.tuples(st.just(0))),
    st.tuples(st.sampled_from(["directional_derivative", "adjoint_derivative"]),
              st.tuples(st.lists(good_vr("od"), min_size=1, max_size=4),
                        st.lists(good_vr("is"), min_size=1, max_size=4),
                        st.lists(st.floats(-10, 10), min_size=1, max_size=3))),
]
SANE_COMMON += [st.tuples(st.just("roundtrip"),
                          st.tuples(st.sampled_from(["none", "none", "flip", "truncate",
                                                     "extend"]), st.integers(0, 4000)))] * 2
SANE_CS = [
    st.tuples(st.just("do_step"), st.tuples(st.none(), st.floats(1e-3, 0.05), st.just(1))),
    st.tuples(st.just("get_output_derivatives"),
              st.lists(st.tuples(good_vr("o"), st.integers(1, 1)), min_size=1, max_size=3)),
]
SANE_ME = [
    st.tuples(st.just("set_time"), st.tuples(st.floats(0, 10))),
    st.tuples(st.just("set_continuous_states_nx"), st.lists(small, min_size=1, max_size=7)),
    st.tuples(st.sampled_from(["get_derivatives", "get_continuous_states"]), st.just([0])),
    st.tuples(st.just("completed_integrator_step"), st.tuples(st.integers(0, 1))),
]

INIT = [["enter_init", [True, 1e-8, 0.0, False, 0.0]], ["exit_init", []]]


@st.composite
def sequence(draw, kind):
    wild = st.one_of(*(COMMON + (CS_ONLY if kind == 1 else ME_ONLY)))
    sane = st.one_of(*(SANE_COMMON + (SANE_CS if kind == 1 else SANE_ME)))
    mix = draw(st.sampled_from([(1, 0), (3, 1), (1, 1), (1, 3), (0, 1)]))   # wild : sane
    calls = [wild] * mix[0] + [sane] * mix[1]
    head = draw(st.sampled_from(["none", "init", "init", "init_ct"]))
    pre = [] if head == "none" else [list(c) for c in INIT]
    if head == "init_ct" and kind == 0:
        pre += [["update_discrete_states", []], ["enter_ct_mode", []]]
    body = draw(st.lists(st.one_of(*calls), min_size=3, max_size=40))
    return {"kind": kind, "guid_ok": draw(st.sampled_from([True] * 30 + [False])),
            "logging": draw(st.integers(0, 1)),
            "event_mode": draw(st.sampled_from([0] * 30 + [1])) if kind == 1 else 0,
            "calls": pre + [[n, json.loads(json.dumps(a))] for n, a in body]}


def generate(kind, n):
    out = []

    @settings(max_examples=n, derandomize=True, deadline=None, database=None,
              suppress_health_check=list(HealthCheck))
    @given(sequence(kind))
    def collect(seq):
        out.append(seq)

    collect()
    return out


def run_batch(info, seqs, work, tag):
    batch = os.path.join(work, "%s-%s.json" % (info["name"], tag))
    result = batch + ".result"
    with open(batch, "w") as f:
        json.dump({"so": info["so"], "guid": info["guid"], "model": info["model"],
                   "sequences": seqs}, f)
    try:
        p = subprocess.run([sys.executable, WORKER, batch, result], capture_output=True,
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
        return ["%s %s: worker %s at sequence %d; reproducer %s\n%s\n%s" % (
            info["name"], tag, rc, k, repro, json.dumps(seqs[k]), err)], k, {}
    with open(result) as f:
        results = json.load(f)
    problems, hist = [], {}
    for k, r in enumerate(results):
        for (name, _), status in zip(expand(seqs[k]["calls"]), r["statuses"]):
            hist[name, status] = hist.get((name, status), 0) + 1
        if r["violations"]:
            problems.append("%s %s seq %d: %s\n  calls: %s\n  messages: %s" % (
                info["name"], tag, k, r["violations"], json.dumps(seqs[k]["calls"]),
                r["messages"][:5]))
    return problems, len(seqs), hist


@pytest.fixture(scope="module")
def fmus3(tmp_path_factory):
    d = tmp_path_factory.mktemp("fmus3")
    return {n: fmu_info.extract3(n, d) for n in fmu_info.FMI3_FMUS}


def test_random_fmi3_call_sequences_never_crash_hang_or_misbehave(fmus3, tmp_path):
    cs = generate(1, N_CS)
    me = generate(0, N_ME)
    jobs = [(fmus3[n], cs, "cs") for n in fmus3] + [(fmus3[n], me, "me") for n in ME_SUBSET]
    with ThreadPoolExecutor(max_workers=2) as ex:
        results = list(ex.map(lambda j: run_batch(j[0], j[1], str(tmp_path), j[2]), jobs))
    problems = [p for ps, _, _ in results for p in ps]
    executed = sum(n for _, n, _ in results)
    total = {}
    for _, _, hist in results:
        for (name, status), v in hist.items():
            total.setdefault(name, [0] * 4)[status if status in range(4) else 3] += v
    n_calls = sum(sum(v) for v in total.values())
    print("\nFMI 3: executed %d sequences (%d calls) on %d FMU batches"
          % (executed, n_calls, len(jobs)))
    print("calls by status [OK, Warning, Discard, Error]:")
    for name in sorted(total):
        print("  %-26s %s" % (name, total[name]))
    assert not problems, "\n\n".join(problems[:20]) + "\n(%d problems)" % len(problems)
    assert executed >= (N_CS * len(fmus3) + N_ME * len(ME_SUBSET)) * 0.99
    # the sequences reach the states that matter: stepping, integrating, state round trips
    # succeed (measured with the defaults: 400+ doSteps, 100+ derivative evaluations)
    assert total["do_step"][0] > 200 and total["get_derivatives"][0] > 50
    assert total["deserialize"][0] > 200 and total["get_output_derivatives"][0] > 50
