"""Functional tests of the FMI 2.0 runtime with the hand-written oscillator FMU."""

import ctypes
import subprocess
import threading

import numpy as np
import pytest

import fmpy
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Model, FMU2Slave, fmi2Discard, fmi2LastSuccessfulTime, fmi2Terminated, \
    fmi2DoStepStatus
from fmpy.validation import validate_fmu

from mf_runtime_helpers import (VR, compile_shared_one_command, oscillator_response, ramp_input,
                                sine_input, step_input, HERE, RUNTIME)

Y, V, U = VR["y"], VR["v"], VR["u"]


# ---- helpers ------------------------------------------------------------------------------

def slave(o, name="osc"):
    s = FMU2Slave(guid=o.guid, unzipDirectory=o.unzip, modelIdentifier=o.model_id,
                  instanceName=name)
    s.instantiate()
    return s


def model(o, name="osc_me"):
    s = FMU2Model(guid=o.guid, unzipDirectory=o.unzip, modelIdentifier=o.model_id,
                  instanceName=name)
    s.instantiate()
    return s


def stats(s):
    out = (ctypes.c_double * 3)()
    f = s.dll.mf_stats
    f.argtypes = [ctypes.c_void_p, ctypes.POINTER(ctypes.c_double)]
    f.restype = ctypes.c_int
    assert f(s.component, out) == 0
    return list(out)


def init_cs(s, tol, stop, params=(), u0=None):
    s.setupExperiment(tolerance=tol, startTime=0.0, stopTime=stop)
    s.enterInitializationMode()
    for name, value in dict(params).items():
        s.setReal([VR[name]], [value])
    if u0 is not None:
        s.setReal([U], [u0])
    s.exitInitializationMode()


def run_cs(s, t0, n, h, u=None, du=None, order=3):
    """n steps of size h from t0; u(t) sets the input value, du(t) its derivatives."""
    out = []
    for i in range(n):
        t = t0 + i * h
        if u is not None:
            s.setReal([U], [u(t)])
        if du is not None and order > 0:
            s.setRealInputDerivatives([U] * order, list(range(1, order + 1)), list(du(t))[:order])
        s.doStep(t, h)
        out.append(s.getReal([Y, V]))
    return np.array(out)


def simulate_cs(o, T=10.0, h=0.01, tol=1e-10, params=(), u=None, du=None, order=3):
    s = slave(o)
    try:
        init_cs(s, tol, T, params, None if u is None else u(0.0))
        n = int(round(T / h))
        res = run_cs(s, 0.0, n, h, u, du, order)
        st = stats(s)
        s.terminate()
    finally:
        s.freeInstance()
    return np.arange(1, n + 1) * h, res, st


# ---- structure ------------------------------------------------------------------------------

def test_validate_fmu(oscillator, sine_source):
    assert validate_fmu(oscillator.fmu) == []
    assert validate_fmu(sine_source.fmu) == []


def test_only_fmi_symbols_exported(oscillator):
    out = subprocess.run(["nm", "-D", "--defined-only", oscillator.so], capture_output=True,
                         text=True, check=True).stdout
    names = {line.split()[-1] for line in out.splitlines() if line.strip()}
    assert names - {n for n in names if n.startswith("fmi2")} == {"mf_stats"}
    assert len([n for n in names if n.startswith("fmi2")]) == 44   # the whole FMI 2.0 API


def test_no_global_mutable_state(oscillator):
    """No writable data (.data/.bss) besides the C start files' own: instances are
    independent.  The symbol table of the FMU keeps the static (local) symbols too."""
    table = subprocess.run(["objdump", "-t", oscillator.so], capture_output=True, text=True,
                           check=True).stdout
    crt = {"completed.0", "__dso_handle", "__TMC_END__"}
    writable = [line for line in table.splitlines()
                if any(f" {sec}\t" in line for sec in (".data", ".bss"))
                and line.split()[-1] not in crt]
    assert writable == []


def test_compiles_with_the_exporter_command(tmp_path):
    # the fixture builds with -std=c99 -Wall -Wextra -pedantic -Werror; this is the
    # exporter's plain single command
    compile_shared_one_command(HERE / "testmodel" / "model.c", tmp_path / "plain.so")


def test_no_test_code_in_runtime_folder():
    for src in RUNTIME.glob("*.c"):
        assert "main(" not in src.read_text(), src


# ---- accuracy -------------------------------------------------------------------------------

def test_cs_step_response(oscillator):
    F = 0.04
    t, res, st = simulate_cs(oscillator, T=10.0, h=0.01, tol=1e-10, u=lambda t: F)
    ref = oscillator_response(t, **step_input(F))
    err = np.max(np.abs(res - ref))
    assert err < 1e-7
    assert err < 1e-11   # what the integrator actually achieves at tol 1e-10
    accepted, rejected, evals = st
    # The carried step size means no restart per communication step: far fewer than
    # the ~7 evaluations per doStep a fresh start would need at the very least.
    assert accepted >= 1000 and evals < 6 * accepted + 2 * 1000 + 10
    assert rejected < 0.1 * accepted


def test_cs_initial_state_from_parameters(oscillator):
    t, res, _ = simulate_cs(oscillator, T=5.0, h=0.05, tol=1e-10,
                            params=dict(x0=0.01, v0=-0.02, m=2.0, d=0.3))
    ref = oscillator_response(t, m=2.0, d=0.3, x0=0.01, v0=-0.02)
    assert np.max(np.abs(res - ref)) < 1e-10


def test_state_start_values_can_be_set_before_initialization_ends(oscillator):
    """States with a fixed start are initial="exact" in the exporter's modelDescription,
    so FMI 2 lets the importer set them in Instantiated and InitializationMode.  (The
    test model's states are start(p)-calculated, so fmpy itself would not set them.)"""
    s = slave(oscillator)
    try:
        s.setupExperiment(tolerance=1e-10, startTime=0.0)
        s.setReal([VR["x1"]], [0.01])            # Instantiated
        s.enterInitializationMode()
        s.setReal([VR["x2"]], [-0.02])           # InitializationMode
        s.setReal([VR["x0"]], [0.5])             # overridden by the explicit x1 start
        assert s.getReal([VR["x1"], VR["x2"], Y]) == [0.01, -0.02, 0.01]
        s.exitInitializationMode()
        res = run_cs(s, 0.0, 10, 0.1)
        with pytest.raises(FMICallException):
            s.setReal([VR["x1"]], [0.0])         # not after initialization
    finally:
        s.freeInstance()
    ref = oscillator_response(np.arange(1, 11) * 0.1, x0=0.01, v0=-0.02)
    assert np.max(np.abs(res - ref)) < 1e-11


def test_cs_default_tolerance_is_used(oscillator):
    """Without toleranceDefined the model's default (1e-8) applies."""
    s = slave(oscillator)
    try:
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.setReal([VR["x0"]], [0.01])
        s.exitInitializationMode()
        res = run_cs(s, 0.0, 100, 0.1)
    finally:
        s.freeInstance()
    err = np.max(np.abs(res - oscillator_response(np.arange(1, 101) * 0.1, x0=0.01)))
    assert 1e-14 < err < 1e-8


def test_simulate_fmu_cs_and_me(oscillator):
    sig = np.array([(0.0, 0.04), (10.0, 0.04)], dtype=[("time", float), ("u", float)])
    for fmi_type in ("CoSimulation", "ModelExchange"):
        r = fmpy.simulate_fmu(oscillator.fmu, fmi_type=fmi_type, relative_tolerance=1e-10,
                              start_values={"x0": 0.01}, input=sig, output=["y", "v"],
                              output_interval=0.01)
        ref = oscillator_response(r["time"], x0=0.01, **step_input(0.04))
        err = max(np.max(np.abs(r["y"] - ref[:, 0])), np.max(np.abs(r["v"] - ref[:, 1])))
        assert err < 1e-7, fmi_type


def test_input_derivatives_sine(oscillator):
    A, W, h, T = 0.04, 3.0, 0.05, 5.0

    def u(t):
        return A * np.sin(W * t)

    def du(t):
        return [A * W * np.cos(W * t), -A * W ** 2 * np.sin(W * t), -A * W ** 3 * np.cos(W * t)]

    errs = []
    for order in (0, 1, 3):
        t, res, _ = simulate_cs(oscillator, T=T, h=h, tol=1e-10, u=u, du=du, order=order)
        errs.append(np.max(np.abs(res[:, 0] - oscillator_response(t, **sine_input(A, W))[:, 0])))
    zoh, first, third = errs
    assert first < zoh / 10
    assert third < zoh / 1000
    # what remains is the Taylor truncation of the input, A (W h)^4 / 24 ~ 1e-6 in u
    assert third < 1e-7


def test_input_ramp_exact_with_first_derivative(oscillator):
    # (fmpy.simulate_fmu(set_input_derivatives=True) is broken in fmpy 0.3.32 for fewer
    # than 9 inputs, hence the hand-written master loop)
    errs = []
    for order in (0, 1):
        t, res, _ = simulate_cs(oscillator, T=5.0, h=0.1, tol=1e-10, u=lambda t: 0.01 + 0.02 * t,
                                du=lambda t: [0.02], order=order)
        ref = oscillator_response(t, **ramp_input(0.01, 0.02))
        errs.append(np.max(np.abs(res - ref)))
    assert errs[1] < 1e-11 < 1e-5 < errs[0]


def test_setting_input_value_resets_its_derivatives(oscillator):
    def run(set_derivative_first):
        s = slave(oscillator)
        try:
            init_cs(s, 1e-10, None, u0=0.0)
            out = []
            for i in range(50):
                if set_derivative_first:
                    s.setRealInputDerivatives([U, U], [1, 2], [5.0, 1.0])
                s.setReal([U], [0.01 * i])
                s.doStep(0.1 * i, 0.1)
                out.append(s.getReal([Y]))
            return np.array(out)
        finally:
            s.freeInstance()
    assert np.array_equal(run(True), run(False))


def test_inputs_follow_their_polynomial_until_set_again(oscillator):
    """After a doStep with input derivatives the input is the polynomial at the new time
    (the value the integrator used there), and the outputs and output derivatives are
    computed from it: a plain Jacobi importer then couples at its extrapolation order.
    Without a new fmi2SetReal the next step continues the same polynomial."""
    s = slave(oscillator)
    try:
        init_cs(s, 1e-10, None, u0=0.0)
        s.setRealInputDerivatives([U], [1], [0.02])
        s.doStep(0.0, 0.5)
        y1, v1, u1 = s.getReal([Y, V, U])
        dv1 = s.getRealOutputDerivatives([V], [1])[0]
        s.doStep(0.5, 0.5)   # nothing set: u = 0.02 t goes on
        y2, u2 = s.getReal([Y, U])
        s.setReal([U], [0.0])     # a new value without derivatives: held from here on
        s.doStep(1.0, 0.5)
        y3, u3 = s.getReal([Y, U])
    finally:
        s.freeInstance()
    assert u1 == 0.5 * 0.02 and u2 == 0.02 * 1.0 and u3 == 0.0
    x_half = oscillator_response([0.5], **ramp_input(0.0, 0.02))[0]
    assert abs(y1 - x_half[0]) < 1e-11
    m, k, d = 1.0, 4.0, 0.4    # the test model's defaults (oscillator_response's too)
    assert abs(dv1 - (u1 - k * y1 - d * v1) / m) < 1e-14   # from u(0.5), not from u = 0
    x_one = oscillator_response([1.0], **ramp_input(0.0, 0.02))[0]
    assert abs(y2 - x_one[0]) < 1e-11
    x_held = oscillator_response([0.5], x0=x_one[0], v0=x_one[1])[0]
    assert abs(y3 - x_held[0]) < 1e-11


def test_values_after_a_step_are_those_of_the_new_point(oscillator):
    """doStep takes the values at the new communication point from its last stage when
    that was evaluated there (same time, states and inputs), else evaluates them: either
    way getReal after the step gives the bits Model Exchange gives at that time, state
    and input -- through steps with input derivatives of every order, internal steps
    rejected (a loose tolerance, long steps), and an input -0.0 without derivatives (the
    last stage saw +0.0: evaluated again)."""
    unknowns = [Y, V, VR["dx1"], VR["dx2"], VR["F_spring"]]
    cs, me = slave(oscillator), model(oscillator, "osc_me_values")
    try:
        init_cs(cs, 1e-4, None, u0=0.3)
        me.setupExperiment(startTime=0.0)
        me.enterInitializationMode()
        me.exitInitializationMode()
        me.newDiscreteStates()
        me.enterContinuousTimeMode()
        t, seen = 0.0, []
        plan = [(0.3, [0.5, -0.2, 0.9]), (None, None), (-0.0, None), (0.1, [2.0]),
                (0.2, [0.0, 1.5]), (None, None), (0.7, [-1.0, 0.0, 3.0])]
        for u, du in plan * 3:
            if u is not None:
                cs.setReal([U], [u])
            if du is not None:
                cs.setRealInputDerivatives([U] * len(du), list(range(1, len(du) + 1)), du)
            cs.doStep(t, 0.7)
            t += 0.7
            got = np.array(cs.getReal(unknowns))
            x = cs.getReal([VR["x1"], VR["x2"]])
            u_now = cs.getReal([U])[0]
            seen.append(np.signbit(u_now) and u_now == 0.0)
            me.setTime(t)
            me.setContinuousStates((ctypes.c_double * 2)(*x), 2)
            me.setReal([U], [u_now])
            want = np.array(me.getReal(unknowns))
            assert np.array_equal(got.view(np.uint64), want.view(np.uint64)), (t, got, want)
        assert stats(cs)[1] > 0      # some internal steps were rejected
        assert any(seen)             # and the -0.0 input was held as it is
    finally:
        cs.freeInstance()
        me.freeInstance()


def test_tunable_parameter_change_during_simulation(oscillator):
    s = slave(oscillator)
    try:
        init_cs(s, 1e-10, 4.0, params=dict(x0=0.01))
        run_cs(s, 0.0, 20, 0.1)
        s.setReal([VR["k"]], [9.0])
        res = run_cs(s, 2.0, 20, 0.1)
    finally:
        s.freeInstance()
    x2 = oscillator_response([2.0], x0=0.01)[0]
    ref = oscillator_response(np.arange(1, 21) * 0.1, k=9.0, x0=x2[0], v0=x2[1])
    assert np.max(np.abs(res - ref)) < 1e-10


def test_reset_reproduces_the_run(oscillator):
    s = slave(oscillator)
    try:
        runs = []
        for _ in range(2):
            init_cs(s, 1e-9, 3.0, params=dict(x0=0.01), u0=0.02)
            runs.append((run_cs(s, 0.0, 30, 0.1), stats(s)))
            s.terminate()
            s.reset()
        assert np.array_equal(runs[0][0], runs[1][0]) and runs[0][1] == runs[1][1]
    finally:
        s.freeInstance()


# ---- derivatives ----------------------------------------------------------------------------

def test_directional_derivatives_vs_finite_differences(oscillator):
    p = dict(m=1.5, k=3.0, d=0.7)
    me = model(oscillator)
    try:
        me.setupExperiment(startTime=0.0)
        me.enterInitializationMode()
        for n, v in p.items():
            me.setReal([VR[n]], [v])
        me.exitInitializationMode()
        me.newDiscreteStates()
        me.enterContinuousTimeMode()
        x = np.array([0.012, -0.03])
        u0 = 0.05
        me.setContinuousStates((ctypes.c_double * 2)(*x), 2)
        me.setReal([U], [u0])
        unknowns = [VR["dx1"], VR["dx2"], Y, V]
        knowns = [VR["x1"], VR["x2"], U]
        J = np.array([me.getDirectionalDerivative(unknowns, [kv], [1.0]) for kv in knowns]).T

        def f(xx, uu):
            me.setContinuousStates((ctypes.c_double * 2)(*xx), 2)
            me.setReal([U], [uu])
            return np.array(me.getReal(unknowns))
        eps = 1e-6
        Jfd = np.zeros((4, 3))
        for j in range(2):
            dx = np.zeros(2)
            dx[j] = eps
            Jfd[:, j] = (f(x + dx, u0) - f(x - dx, u0)) / (2 * eps)
        Jfd[:, 2] = (f(x, u0 + eps) - f(x, u0 - eps)) / (2 * eps)
        assert np.allclose(J, Jfd, rtol=1e-7, atol=1e-9)
        # a combined seed is the linear combination
        seed = [0.3, -1.2, 2.0]
        assert np.allclose(me.getDirectionalDerivative(unknowns, knowns, seed), J @ seed, rtol=1e-14)
        expected = np.array([[0, 1, 0], [-p["k"] / p["m"], -p["d"] / p["m"], 1 / p["m"]],
                             [1, 0, 0], [0, 1, 0]])
        assert np.allclose(J, expected, rtol=1e-15)
    finally:
        me.freeInstance()


def test_output_derivatives(oscillator, sine_source):
    s = slave(oscillator)
    try:
        init_cs(s, 1e-10, None, params=dict(x0=0.01), u0=0.03)
        s.setRealInputDerivatives([U], [1], [0.5])
        s.doStep(0.0, 0.7)
        dy, dv = s.getRealOutputDerivatives([Y, V], [1, 1])
        v, dx2 = s.getReal([V, VR["dx2"]])
        assert dy == pytest.approx(v, rel=1e-14) and dv == pytest.approx(dx2, rel=1e-14)
    finally:
        s.freeInstance()
    # explicit time dependence and input derivative in a stateless model
    a = slave(sine_source, "alg")
    try:
        a.setupExperiment(tolerance=1e-8, startTime=0.0, stopTime=1.0)
        a.enterInitializationMode()
        a.exitInitializationMode()
        a.setReal([2], [0.25])
        a.setRealInputDerivatives([2], [1], [0.5])
        a.doStep(0.0, 0.4)
        (dy,) = a.getRealOutputDerivatives([3], [1])
        (y,) = a.getReal([3])
        # u at the end of the step: its polynomial 0.25 + 0.5 t (what the step integrated)
        assert y == pytest.approx(2 * np.sin(3 * 0.4) + 0.25 + 0.5 * 0.4, rel=1e-15)
        assert dy == pytest.approx(2 * 3 * np.cos(3 * 0.4) + 0.5, rel=1e-9)
        assert stats(a) == [0, 0, 0]   # nothing to integrate
    finally:
        a.freeInstance()


def test_stateless_model_simulates(sine_source):
    for fmi_type in ("CoSimulation", "ModelExchange"):
        r = fmpy.simulate_fmu(sine_source.fmu, fmi_type=fmi_type, output_interval=0.01)
        assert np.allclose(r["y"], 2 * np.sin(3 * r["time"]), rtol=0, atol=1e-14), fmi_type


# ---- FMU state --------------------------------------------------------------------------------

def test_fmu_state_roundtrip_is_exact(oscillator):
    def u(t):
        return 0.04 * np.sin(2 * t)

    def du(t):
        return [0.08 * np.cos(2 * t)]
    s = slave(oscillator, "a")
    b = slave(oscillator, "b")
    try:
        init_cs(s, 1e-10, 10.0, params=dict(x0=0.01), u0=u(0))
        run_cs(s, 0.0, 20, 0.1, u, du, 1)
        state = s.getFMUstate()
        st0 = stats(s)
        first = run_cs(s, 2.0, 20, 0.1, u, du, 1)
        st1 = stats(s)
        s.setFMUstate(state)
        assert stats(s) == st0
        again = run_cs(s, 2.0, 20, 0.1, u, du, 1)
        assert np.array_equal(first, again) and stats(s) == st1

        blob = s.serializeFMUstate(state)
        # a fresh instance in Instantiated takes over the complete state (including the
        # StepComplete mode) and continues bit-identically
        other = b.deSerializeFMUstate(blob)
        b.setFMUstate(other)
        third = run_cs(b, 2.0, 20, 0.1, u, du, 1)
        assert np.array_equal(first, third)
        assert bytes(b.serializeFMUstate(other)) == bytes(blob)
        b.freeFMUstate(other)
        s.freeFMUstate(state)
    finally:
        s.freeInstance()
        b.freeInstance()


def test_me_fmu_state_roundtrip(oscillator):
    me = model(oscillator)
    try:
        me.setupExperiment(startTime=0.0)
        me.enterInitializationMode()
        me.exitInitializationMode()
        me.newDiscreteStates()
        me.enterContinuousTimeMode()
        me.setTime(1.25)
        me.setContinuousStates((ctypes.c_double * 2)(0.01, 0.02), 2)
        state = me.getFMUstate()
        me.setTime(3.0)
        me.setContinuousStates((ctypes.c_double * 2)(0.5, 0.5), 2)
        blob = me.serializeFMUstate(state)
        me.setFMUstate(me.deSerializeFMUstate(blob))
        assert me.getReal([VR["time"], VR["x1"], VR["x2"]]) == [1.25, 0.01, 0.02]
    finally:
        me.freeInstance()


# ---- independence ------------------------------------------------------------------------------

def test_two_instances_interleaved(oscillator):
    ref_a = simulate_cs(oscillator, T=3.0, h=0.1, params=dict(x0=0.01))[1]
    ref_b = simulate_cs(oscillator, T=3.0, h=0.1, params=dict(x0=-0.02, k=9.0))[1]
    a, b = slave(oscillator, "a"), slave(oscillator, "b")
    try:
        init_cs(a, 1e-10, 3.0, params=dict(x0=0.01))
        init_cs(b, 1e-10, 3.0, params=dict(x0=-0.02, k=9.0))
        ra, rb = [], []
        for i in range(30):
            a.doStep(0.1 * i, 0.1)
            b.doStep(0.1 * i, 0.1)
            ra.append(a.getReal([Y, V]))
            rb.append(b.getReal([Y, V]))
        assert np.array_equal(ra, ref_a) and np.array_equal(rb, ref_b)
    finally:
        a.freeInstance()
        b.freeInstance()


def test_two_threads(oscillator):
    cases = [dict(x0=0.01), dict(x0=-0.02, k=9.0, d=0.1)]
    ref = [simulate_cs(oscillator, T=20.0, h=0.01, params=c)[1] for c in cases]
    results = [None, None]

    def work(i):
        results[i] = simulate_cs(oscillator, T=20.0, h=0.01, params=cases[i])[1]
    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for i in range(2):
        assert np.array_equal(results[i], ref[i])


# ---- status and logging ------------------------------------------------------------------------

def test_status_functions(oscillator):
    s = slave(oscillator)
    try:
        init_cs(s, 1e-8, 1.0)
        s.doStep(0.0, 0.25)
        assert s.getRealStatus(fmi2LastSuccessfulTime) == 0.25
        assert s.getBooleanStatus(fmi2Terminated) is False
        with pytest.raises(FMICallException) as e:
            s.getStatus(fmi2DoStepStatus)
        assert e.value.status == fmi2Discard
        s.doStep(0.25, 0.75)   # ends exactly at stopTime
        assert s.getRealStatus(fmi2LastSuccessfulTime) == 1.0
    finally:
        s.freeInstance()


def test_debug_logging_categories(oscillator):
    from fmpy.fmi2 import fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, \
        fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE
    from fmpy import calloc, free
    messages = []

    def logger(env, name, status, category, message):
        messages.append((status, category.decode(), message.decode()))
    cb = fmi2CallbackFunctions()
    cb.logger = fmi2CallbackLoggerTYPE(logger)
    cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    s = FMU2Slave(guid=oscillator.guid, unzipDirectory=oscillator.unzip,
                  modelIdentifier=oscillator.model_id, instanceName="log")
    s.instantiate(callbacks=cb)
    try:
        s.setupExperiment(startTime=0.0)
        assert messages == []                       # logging off: silent
        s.setDebugLogging(True, ["logFmiCall"])
        s.enterInitializationMode()
        assert messages[-1] == (0, "logFmiCall", "fmi2EnterInitializationMode")
        status = s.fmi2SetDebugLogging(s.component, 1, 1,
                                       (ctypes.c_char_p * 1)(b"noSuchCategory"))
        assert status == 1 and "noSuchCategory" in messages[-1][2]
        s.setDebugLogging(False, [])
        n = len(messages)
        s.exitInitializationMode()
        assert len(messages) == n
        # errors are reported even with logging off
        with pytest.raises(FMICallException) as e:
            s.setReal([VR["y"]], [1.0])
        assert e.value.status == 3
        assert messages[-1][0] == 3 and "fmi2SetReal" in messages[-1][2]
        assert "\"y\"" in messages[-1][2] and "StepComplete" in messages[-1][2]
    finally:
        s.freeInstance()


@pytest.mark.parametrize("t0, sliver", [(0.0, 1e-300), (0.3, 1.1e-16), (1e4, 1e-13)])
def test_an_ordinary_step_after_a_legal_sliver_step_succeeds(oscillator, t0, sliver):
    """A float-rounding remainder of a communication step (far below the integrator's
    minimum step) is legal; the step estimate it leaves must not make the next ordinary
    doStep fail with "step size below the minimum"."""
    s = slave(oscillator)
    try:
        s.setupExperiment(tolerance=1e-10, startTime=t0, stopTime=None)
        s.enterInitializationMode()
        s.setReal([VR["x0"]], [0.01])
        s.exitInitializationMode()
        s.doStep(t0, sliver)
        s.doStep(t0 + sliver, 0.01)
        s.doStep(t0 + sliver + 0.01, 0.5)
        (y,) = s.getReal([Y])
    finally:
        s.freeInstance()
    ref = oscillator_response([0.51 + sliver], x0=0.01)[0]
    assert abs(y - ref[0]) < 1e-10
