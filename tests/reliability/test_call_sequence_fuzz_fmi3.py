"""Random FMI 3.0 call sequences against every checked-in FMI 3 FMU (fmus/fmi3/), in
subprocesses: the FMI 3 sibling of test_call_sequence_fuzz.py, with the same kinds of
arguments (invalid value references, NaN/Inf/huge values, bad steps and communication
points, calls in the wrong state, corrupted serialized states) plus what FMI 3 adds:
nValues that do not match, adjoint derivatives, Step/Event/Configuration Mode calls,
the counts, the Int32/Boolean/String/Binary accessors on Float64-only models; legal sliver
steps as in the FMI 2 fuzzer (an ordinary fmi3DoStep after one must succeed).

Reproduce a finding:  python tests/reliability/fmi3_worker.py <repro.json> /tmp/out.json
"""

import os
from concurrent.futures import ThreadPoolExecutor

import pytest
from hypothesis import strategies as st

import fmu_info
from test_call_sequence_fuzz import (ME_ARRAYS, ROUNDTRIP, SANE_ME, SLIVER, STATE_WILD, cats,
                                     generate, good_vr, make_sequence, positive, real,
                                     run_batch, slot, small, step, value_for_set, vr, vr_list,
                                     when)

HERE = os.path.dirname(os.path.abspath(__file__))
WORKER = os.path.join(HERE, "fmi3_worker.py")
N_CS = int(os.environ.get("MOUNTFMI_FUZZ3_CS", "600"))   # sequences per FMU, Co-Simulation
N_ME = int(os.environ.get("MOUNTFMI_FUZZ3_ME", "500"))   # sequences per FMU, Model Exchange
ME_SUBSET = ["Body", "SeriesMount", "QuarterCarSeries", "QuarterCarTypeIII", "RigSeries",
             "BaseExcitation"]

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
] + STATE_WILD + [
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
    SLIVER,
]
ME_ONLY = [
    st.tuples(st.just("enter_ct_mode"), st.just([])),
    st.tuples(st.just("enter_ct_mode"), st.just([])),
] + ME_ARRAYS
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
SANE_COMMON += [ROUNDTRIP] * 2
SANE_CS = [
    st.tuples(st.just("do_step"), st.tuples(st.none(), st.floats(1e-3, 0.05), st.just(1))),
    SLIVER,
    st.tuples(st.just("get_output_derivatives"),
              st.lists(st.tuples(good_vr("o"), st.integers(1, 1)), min_size=1, max_size=3)),
]

INIT = [["enter_init", [True, 1e-8, 0.0, False, 0.0]], ["exit_init", []]]


sequence = make_sequence(
    COMMON, CS_ONLY, ME_ONLY, SANE_COMMON, SANE_CS, SANE_ME, INIT,
    [["update_discrete_states", []], ["enter_ct_mode", []]],
    extra=lambda draw, kind: {"event_mode": draw(st.sampled_from([0] * 30 + [1]))
                              if kind == 1 else 0})


@pytest.fixture(scope="module")
def fmus3(tmp_path_factory):
    d = tmp_path_factory.mktemp("fmus3")
    return {n: fmu_info.extract3(n, d) for n in fmu_info.FMI3_FMUS}


def test_random_fmi3_call_sequences_never_crash_hang_or_misbehave(fmus3, tmp_path):
    cs = generate(1, N_CS, sequence)
    me = generate(0, N_ME, sequence)
    me_fmus = [n for n in ME_SUBSET if n in fmus3]   # all of them, but for MOUNTFMI_FUZZ_FMU_DIR
    jobs = [(fmus3[n], cs, "cs") for n in fmus3] + [(fmus3[n], me, "me") for n in me_fmus]
    hist = {}
    with ThreadPoolExecutor(max_workers=2) as ex:
        results = list(ex.map(lambda j: run_batch(j[0], j[1], str(tmp_path), j[2],
                                                  worker=WORKER, hist_out=hist), jobs))
    problems = [p for ps, _ in results for p in ps]
    executed = sum(n for _, n in results)
    total = {}
    for (_, _, name, status), v in hist.items():
        total.setdefault(name, [0] * 4)[status if status in range(4) else 3] += v
    n_calls = sum(sum(v) for v in total.values())
    print("\nFMI 3: executed %d sequences (%d calls) on %d FMU batches"
          % (executed, n_calls, len(jobs)))
    print("calls by status [OK, Warning, Discard, Error]:")
    for name in sorted(total):
        print("  %-26s %s" % (name, total[name]))
    assert not problems, "\n\n".join(problems[:20]) + "\n(%d problems)" % len(problems)
    assert executed >= (N_CS * len(fmus3) + N_ME * len(me_fmus)) * 0.99
    # the sequences reach the states that matter: stepping, integrating, state round trips
    # succeed (measured with the defaults: 400+ doSteps, 100+ derivative evaluations)
    assert total["do_step"][0] > 200 and total["get_derivatives"][0] > 50
    assert total["deserialize"][0] > 200 and total["get_output_derivatives"][0] > 50
    assert total["sliver"][0] >= 20 * len(fmus3), total["sliver"]   # the sliver oracle in play
