"""Executes batches of FMI 3.0 call sequences on one FMU binary through plain ctypes.

    python fmi3_worker.py <batch.json> <result.json>

The FMI 3 sibling of fmi2_worker.py (same batch and result format, same oracle): a fresh
instance per sequence (kind 1: Co-Simulation, 0: Model Exchange), each call's status
checked to be OK, Warning, Discard or Error, values returned with OK finite, and after
an fmi3Error only the calls fmi3.c allows in the Error state may be accepted (Reset,
FreeInstance, SetDebugLogging, the getters, the FMU-state functions, the counts, the
nominals and the output derivatives).  Abstract value references as in fmi2_worker.
"""

import ctypes as C
import math
import sys

from fuzz_common import (ME_ARRAY_CALLS, STATE_CALLS, BaseRunner, Seq, arr,  # noqa: F401
                         check, expand, free_states, main, me_array_call, sliver_call,
                         state_call)

OK, WARNING, DISCARD, ERROR, FATAL = range(5)
# fmi3.c: the masks M_ANY_BUT_FATAL, M_LIFECYCLE, M_GET, M_ME_GET, M_NOMINALS, M_COUNTS and
# M_OUT_DER include the Error state; every other function must refuse there
ALLOWED_IN_ERROR = {"reset", "set_debug_logging", "get_float64", "get_int32", "get_boolean",
                    "get_string", "get_binary", "get_fmustate", "set_fmustate",
                    "free_fmustate", "serialized_size", "serialize", "deserialize",
                    "directional_derivative", "adjoint_derivative", "get_derivatives",
                    "get_event_indicators", "get_continuous_states", "get_nominals",
                    "get_output_derivatives", "get_number_of", "enter_configuration_mode",
                    "exit_configuration_mode", "evaluate_discrete_states",
                    "get_variable_dependencies"}

LOGMSG = C.CFUNCTYPE(None, C.c_void_p, C.c_int, C.c_char_p, C.c_char_p)
INTERMEDIATE = C.CFUNCTYPE(None, C.c_void_p, C.c_double, C.c_bool, C.c_bool, C.c_bool,
                           C.c_bool, C.POINTER(C.c_bool), C.POINTER(C.c_double))


def load(so):
    lib = C.CDLL(so)
    V, D, I, S, B = C.c_void_p, C.c_double, C.c_int, C.c_size_t, C.c_bool
    P = C.POINTER
    U = P(C.c_uint)
    sig = {
        "fmi3InstantiateCoSimulation": (V, [C.c_char_p, C.c_char_p, C.c_char_p, B, B, B, B,
                                            U, S, V, LOGMSG, INTERMEDIATE]),
        "fmi3InstantiateModelExchange": (V, [C.c_char_p, C.c_char_p, C.c_char_p, B, B, V,
                                             LOGMSG]),
        "fmi3FreeInstance": (None, [V]),
        "fmi3SetDebugLogging": (I, [V, B, S, P(C.c_char_p)]),
        "fmi3EnterInitializationMode": (I, [V, B, D, D, B, D]),
        "fmi3ExitInitializationMode": (I, [V]), "fmi3Terminate": (I, [V]),
        "fmi3Reset": (I, [V]), "fmi3EnterEventMode": (I, [V]), "fmi3EnterStepMode": (I, [V]),
        "fmi3EnterConfigurationMode": (I, [V]), "fmi3ExitConfigurationMode": (I, [V]),
        "fmi3EvaluateDiscreteStates": (I, [V]),
        "fmi3GetFloat64": (I, [V, U, S, P(D), S]), "fmi3SetFloat64": (I, [V, U, S, P(D), S]),
        "fmi3GetInt32": (I, [V, U, S, P(C.c_int32), S]),
        "fmi3SetInt32": (I, [V, U, S, P(C.c_int32), S]),
        "fmi3GetBoolean": (I, [V, U, S, P(B), S]), "fmi3SetBoolean": (I, [V, U, S, P(B), S]),
        "fmi3GetString": (I, [V, U, S, P(C.c_char_p), S]),
        "fmi3SetString": (I, [V, U, S, P(C.c_char_p), S]),
        "fmi3GetBinary": (I, [V, U, S, P(S), P(C.c_void_p), S]),
        "fmi3GetNumberOfVariableDependencies": (I, [V, C.c_uint, P(S)]),
        "fmi3GetFMUState": (I, [V, P(V)]), "fmi3SetFMUState": (I, [V, V]),
        "fmi3FreeFMUState": (I, [V, P(V)]), "fmi3SerializedFMUStateSize": (I, [V, V, P(S)]),
        "fmi3SerializeFMUState": (I, [V, V, C.c_char_p, S]),
        "fmi3DeserializeFMUState": (I, [V, C.c_char_p, S, P(V)]),
        "fmi3GetDirectionalDerivative": (I, [V, U, S, U, S, P(D), S, P(D), S]),
        "fmi3GetAdjointDerivative": (I, [V, U, S, U, S, P(D), S, P(D), S]),
        "fmi3UpdateDiscreteStates": (I, [V, P(B), P(B), P(B), P(B), P(B), P(D)]),
        "fmi3EnterContinuousTimeMode": (I, [V]),
        "fmi3CompletedIntegratorStep": (I, [V, B, P(B), P(B)]),
        "fmi3SetTime": (I, [V, D]), "fmi3SetContinuousStates": (I, [V, P(D), S]),
        "fmi3GetContinuousStateDerivatives": (I, [V, P(D), S]),
        "fmi3GetEventIndicators": (I, [V, P(D), S]),
        "fmi3GetContinuousStates": (I, [V, P(D), S]),
        "fmi3GetNominalsOfContinuousStates": (I, [V, P(D), S]),
        "fmi3GetNumberOfEventIndicators": (I, [V, P(S)]),
        "fmi3GetNumberOfContinuousStates": (I, [V, P(S)]),
        "fmi3GetOutputDerivatives": (I, [V, U, S, P(I), P(D), S]),
        "fmi3DoStep": (I, [V, D, D, B, P(B), P(B), P(B), P(D)]),
    }
    for name, (res, args) in sig.items():
        f = getattr(lib, name)
        f.restype, f.argtypes = res, args
    return lib


_messages = []


def _log(env, status, category, message):
    if len(_messages) < 50:
        _messages.append((status, (message or b"")[:200].decode(errors="replace")))


LOG = LOGMSG(_log)


class Runner(BaseRunner):
    STATE_FUNCS = ("fmi3GetFMUState", "fmi3SetFMUState", "fmi3FreeFMUState",
                   "fmi3SerializedFMUStateSize", "fmi3SerializeFMUState",
                   "fmi3DeserializeFMUState")
    ME_FUNCS = {"set_continuous_states": "fmi3SetContinuousStates",
                "get_derivatives": "fmi3GetContinuousStateDerivatives",
                "get_event_indicators": "fmi3GetEventIndicators",
                "get_continuous_states": "fmi3GetContinuousStates",
                "get_nominals": "fmi3GetNominalsOfContinuousStates"}

    def instantiate(self, seq):
        token = (self.token if seq.get("guid_ok", True) else "{00000000-bad-token}").encode()
        log = bool(seq.get("logging", 0))
        if seq["kind"] == 1:
            return self.lib.fmi3InstantiateCoSimulation(
                b"fuzz", token, self.m["resources"].encode(), False, log,
                bool(seq.get("event_mode", 0)), False, None,
                0, None, LOG, INTERMEDIATE())
        return self.lib.fmi3InstantiateModelExchange(b"fuzz", token,
                                                     self.m["resources"].encode(), False, log,
                                                     None, LOG)

    def run(self, seq):  # noqa: C901 - one branch per FMI function, like the worker for 2.0
        lib, m = self.lib, self.m
        violations, statuses = [], []
        c = self.instantiate(seq)
        if not c:
            if seq.get("guid_ok", True) and not seq.get("event_mode", 0):
                violations.append([-1, "instantiate", "NULL for a valid token"])
            return violations, statuses
        q = Seq()        # Error state, current time, FMU states and their serializations
        b = [C.c_bool() for _ in range(5)]
        dnext = C.c_double()
        try:
            for i, (name, a) in enumerate(expand(seq["calls"])):
                finite = []
                st = None
                if name == "enter_init":
                    st = lib.fmi3EnterInitializationMode(c, a[0], a[1], a[2], a[3], a[4])
                    if st in (OK, WARNING):
                        q.t_cur = a[2]
                elif name == "exit_init":
                    st = lib.fmi3ExitInitializationMode(c)
                elif name == "terminate":
                    st = lib.fmi3Terminate(c)
                elif name == "reset":
                    st = lib.fmi3Reset(c)
                    if st == OK:
                        q.errored, q.t_cur = False, 0.0
                elif name == "set_debug_logging":
                    cats = [s.encode() for s in a[1]]
                    st = lib.fmi3SetDebugLogging(c, bool(a[0]), len(cats), arr(C.c_char_p, cats))
                elif name == "get_float64":
                    vrs = [self.vr(v) for v in a[0]]
                    nv = max(0, len(vrs) + a[1])            # a[1] != 0: nValues mismatch
                    out = (C.c_double * max(nv, 1))()
                    st = lib.fmi3GetFloat64(c, arr(C.c_uint, vrs), len(vrs), out, nv)
                    finite.append(out[:min(nv, len(vrs))])
                elif name == "set_float64":
                    vrs = [self.vr(v) for v, _ in a[0]]
                    vals = [x for _, x in a[0]]
                    nv = max(0, len(vals) + a[1])
                    st = lib.fmi3SetFloat64(c, arr(C.c_uint, vrs), len(vrs),
                                            arr(C.c_double, (vals + [0.0] * 3)[:max(nv, 1)]), nv)
                elif name in ("get_int32", "get_boolean", "get_string"):
                    vrs = [self.vr(v) for v in a]
                    ct = {"get_int32": C.c_int32, "get_boolean": C.c_bool,
                          "get_string": C.c_char_p}[name]
                    f = {"get_int32": lib.fmi3GetInt32, "get_boolean": lib.fmi3GetBoolean,
                         "get_string": lib.fmi3GetString}[name]
                    st = f(c, arr(C.c_uint, vrs), len(vrs), (ct * max(len(vrs), 1))(), len(vrs))
                elif name == "get_binary":
                    vrs = [self.vr(v) for v in a]
                    n = max(len(vrs), 1)
                    st = lib.fmi3GetBinary(c, arr(C.c_uint, vrs), len(vrs), (C.c_size_t * n)(),
                                           (C.c_void_p * n)(), len(vrs))
                elif name in ("set_int32", "set_boolean", "set_string"):
                    vrs = [self.vr(v) for v, _ in a]
                    xs = [x for _, x in a]
                    if name == "set_int32":
                        st = lib.fmi3SetInt32(c, arr(C.c_uint, vrs), len(vrs),
                                              arr(C.c_int32, xs), len(vrs))
                    elif name == "set_boolean":
                        st = lib.fmi3SetBoolean(c, arr(C.c_uint, vrs), len(vrs),
                                                arr(C.c_bool, [bool(x) for x in xs]), len(vrs))
                    else:
                        st = lib.fmi3SetString(c, arr(C.c_uint, vrs), len(vrs),
                                               arr(C.c_char_p, [b"x"] * len(vrs)), len(vrs))
                elif name == "get_variable_dependencies":
                    n = C.c_size_t(0)
                    st = lib.fmi3GetNumberOfVariableDependencies(c, self.vr(a[0]), C.byref(n))
                elif name == "do_step":
                    t = q.t_cur if a[0] is None else a[0]
                    st = lib.fmi3DoStep(c, t, a[1], bool(a[2]), C.byref(b[0]), C.byref(b[1]),
                                        C.byref(b[2]), C.byref(dnext))
                    if st in (OK, WARNING):
                        q.t_cur = t + a[1]
                        finite.append([dnext.value])
                elif name == "sliver":
                    def do_step(c_, t, h):
                        return lib.fmi3DoStep(c_, t, h, True, C.byref(b[0]), C.byref(b[1]),
                                              C.byref(b[2]), C.byref(dnext))
                    st = sliver_call(do_step, self.f, c, a, q, i, violations,
                                     lambda n, s_: check(i, n, s_, [], q, ALLOWED_IN_ERROR,
                                                         violations, 3))
                elif name == "get_output_derivatives":
                    vrs = [self.vr(v) for v, _ in a]
                    out = (C.c_double * max(len(vrs), 1))()
                    st = lib.fmi3GetOutputDerivatives(
                        c, arr(C.c_uint, vrs), len(vrs), arr(C.c_int, [o for _, o in a]), out,
                        len(vrs))
                    finite.append(out[:len(vrs)])
                elif name in STATE_CALLS:
                    st = state_call(self.f, c, name, a, q, i, violations)
                elif name in ("directional_derivative", "adjoint_derivative"):
                    unk, kn, dv = a
                    u = [self.vr(v) for v in unk]
                    k = [self.vr(v) for v in kn]
                    seed_n, sens_n = (len(k), len(u)) if name == "directional_derivative" \
                        else (len(u), len(k))
                    out = (C.c_double * max(sens_n, 1))()
                    f = (lib.fmi3GetDirectionalDerivative if name == "directional_derivative"
                         else lib.fmi3GetAdjointDerivative)
                    st = f(c, arr(C.c_uint, u), len(u), arr(C.c_uint, k), len(k),
                           arr(C.c_double, (dv * (seed_n + 1))[:seed_n] or [0.0]), seed_n,
                           out, sens_n)
                    if all(math.isfinite(x) for x in dv):
                        finite.append(out[:sens_n])
                elif name == "get_number_of":
                    n = C.c_size_t(0)
                    f = (lib.fmi3GetNumberOfContinuousStates if a[0] else
                         lib.fmi3GetNumberOfEventIndicators)
                    st = f(c, C.byref(n))
                elif name == "enter_event_mode":
                    st = lib.fmi3EnterEventMode(c)
                elif name == "enter_step_mode":
                    st = lib.fmi3EnterStepMode(c)
                elif name == "enter_configuration_mode":
                    st = lib.fmi3EnterConfigurationMode(c)
                elif name == "exit_configuration_mode":
                    st = lib.fmi3ExitConfigurationMode(c)
                elif name == "evaluate_discrete_states":
                    st = lib.fmi3EvaluateDiscreteStates(c)
                elif name == "update_discrete_states":
                    st = lib.fmi3UpdateDiscreteStates(c, *[C.byref(x) for x in b],
                                                      C.byref(dnext))
                elif name == "enter_ct_mode":
                    st = lib.fmi3EnterContinuousTimeMode(c)
                elif name == "completed_integrator_step":
                    st = lib.fmi3CompletedIntegratorStep(c, bool(a[0]), C.byref(b[0]),
                                                         C.byref(b[1]))
                elif name == "set_time":
                    st = lib.fmi3SetTime(c, a[0])
                elif name in ME_ARRAY_CALLS or name.startswith("set_continuous_states"):
                    st = me_array_call(self.me, c, name, a, m["nx"], finite)
                else:
                    raise ValueError("unknown call " + name)

                statuses.append(st)
                check(i, name, st, finite, q, ALLOWED_IN_ERROR, violations, 3)
        finally:
            free_states(self.f, c, q)
            lib.fmi3FreeInstance(c)
        return violations, statuses


if __name__ == "__main__":
    main(sys.argv, load, Runner, _messages)
