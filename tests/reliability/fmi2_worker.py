"""Executes batches of FMI 2.0 call sequences on one FMU binary through plain ctypes.

    python fmi2_worker.py <batch.json> <result.json>

batch.json: {"so", "guid", "model": {"vrs", "nx", "inputs", "outputs", "states",
"derivatives"}, "sequences": [{"kind": 0|1, "calls": [[name, args], ...]}, ...]}.

For every sequence a fresh instance is made, the calls are executed, and the instance
is freed.  Before each sequence its index is written (and flushed) to <result.json>.progress
so that a crash (signal / non-zero exit) or a hang (the caller's timeout) points at the
sequence that caused it.  Checked per call (violations go into the result file):

* the returned status is one of OK, Warning, Discard, Error;
* values returned with status OK are finite;
* after an fmi2Error the instance is in the Error state: only Reset, FreeInstance,
  SetDebugLogging, the getters and the FMU-state functions may be accepted; every other
  call must return fmi2Error (SetFMUstate restores the snapshot's state).

Abstract arguments are resolved against the model: ["v", i] = the i-th value reference
(modulo their number), likewise "i" inputs, "p" parameters, "o" outputs, "s" states,
"d" derivatives; ["x", n] = the raw value reference n (usually invalid).
"""

import ctypes as C
import math
import sys

from fuzz_common import (ALLOWED_STATUS, ME_ARRAY_CALLS, STATE_CALLS, BaseRunner,  # noqa: F401
                         Seq, arr, check, expand, free_states, main, me_array_call,
                         sliver_call, state_call)

OK, WARNING, DISCARD, ERROR, FATAL, PENDING = range(6)
# Calls that the runtime README documents as working in the Error state.
ALLOWED_IN_ERROR = {"reset", "set_debug_logging", "get_real", "get_integer", "get_boolean",
                    "get_string", "get_fmustate", "set_fmustate", "free_fmustate",
                    "serialized_size", "serialize", "deserialize", "directional_derivative",
                    "get_derivatives", "get_event_indicators", "get_continuous_states",
                    "get_nominals", "get_output_derivatives", "cancel_step"}
# (set_continuous_states_nx = set_continuous_states with exactly nx values)

LOGGER = C.CFUNCTYPE(None, C.c_void_p, C.c_char_p, C.c_int, C.c_char_p, C.c_char_p)
ALLOC = C.CFUNCTYPE(C.c_void_p, C.c_size_t, C.c_size_t)
FREE = C.CFUNCTYPE(None, C.c_void_p)
STEPFIN = C.CFUNCTYPE(None, C.c_void_p, C.c_int)


class Callbacks(C.Structure):
    _fields_ = [("logger", LOGGER), ("allocateMemory", ALLOC), ("freeMemory", FREE),
                ("stepFinished", STEPFIN), ("componentEnvironment", C.c_void_p)]


class EventInfo(C.Structure):
    _fields_ = [("newDiscreteStatesNeeded", C.c_int), ("terminateSimulation", C.c_int),
                ("nominalsOfContinuousStatesChanged", C.c_int),
                ("valuesOfContinuousStatesChanged", C.c_int),
                ("nextEventTimeDefined", C.c_int), ("nextEventTime", C.c_double)]


def load(so):
    lib = C.CDLL(so)
    V, D, I, S, P = C.c_void_p, C.c_double, C.c_int, C.c_size_t, C.POINTER
    U = P(C.c_uint)
    sig = {
        "fmi2Instantiate": (V, [C.c_char_p, I, C.c_char_p, C.c_char_p, P(Callbacks), I, I]),
        "fmi2FreeInstance": (None, [V]),
        "fmi2SetDebugLogging": (I, [V, I, S, P(C.c_char_p)]),
        "fmi2SetupExperiment": (I, [V, I, D, D, I, D]),
        "fmi2EnterInitializationMode": (I, [V]), "fmi2ExitInitializationMode": (I, [V]),
        "fmi2Terminate": (I, [V]), "fmi2Reset": (I, [V]), "fmi2CancelStep": (I, [V]),
        "fmi2GetReal": (I, [V, U, S, P(D)]), "fmi2SetReal": (I, [V, U, S, P(D)]),
        "fmi2GetInteger": (I, [V, U, S, P(I)]), "fmi2SetInteger": (I, [V, U, S, P(I)]),
        "fmi2GetBoolean": (I, [V, U, S, P(I)]), "fmi2SetBoolean": (I, [V, U, S, P(I)]),
        "fmi2GetString": (I, [V, U, S, P(C.c_char_p)]),
        "fmi2SetString": (I, [V, U, S, P(C.c_char_p)]),
        "fmi2GetFMUstate": (I, [V, P(V)]), "fmi2SetFMUstate": (I, [V, V]),
        "fmi2FreeFMUstate": (I, [V, P(V)]), "fmi2SerializedFMUstateSize": (I, [V, V, P(S)]),
        "fmi2SerializeFMUstate": (I, [V, V, C.c_char_p, S]),
        "fmi2DeSerializeFMUstate": (I, [V, C.c_char_p, S, P(V)]),
        "fmi2GetDirectionalDerivative": (I, [V, U, S, U, S, P(D), P(D)]),
        "fmi2EnterEventMode": (I, [V]), "fmi2NewDiscreteStates": (I, [V, P(EventInfo)]),
        "fmi2EnterContinuousTimeMode": (I, [V]),
        "fmi2CompletedIntegratorStep": (I, [V, I, P(I), P(I)]),
        "fmi2SetTime": (I, [V, D]), "fmi2SetContinuousStates": (I, [V, P(D), S]),
        "fmi2GetDerivatives": (I, [V, P(D), S]), "fmi2GetEventIndicators": (I, [V, P(D), S]),
        "fmi2GetContinuousStates": (I, [V, P(D), S]),
        "fmi2GetNominalsOfContinuousStates": (I, [V, P(D), S]),
        "fmi2SetRealInputDerivatives": (I, [V, U, S, P(I), P(D)]),
        "fmi2GetRealOutputDerivatives": (I, [V, U, S, P(I), P(D)]),
        "fmi2DoStep": (I, [V, D, D, I]),
        "fmi2GetStatus": (I, [V, I, P(I)]), "fmi2GetRealStatus": (I, [V, I, P(D)]),
        "fmi2GetIntegerStatus": (I, [V, I, P(I)]), "fmi2GetBooleanStatus": (I, [V, I, P(I)]),
        "fmi2GetStringStatus": (I, [V, I, P(C.c_char_p)]),
    }
    for name, (res, args) in sig.items():
        f = getattr(lib, name)
        f.restype, f.argtypes = res, args
    return lib


libc = C.CDLL(None)
_messages = []


def _log(env, name, status, category, message):
    if len(_messages) < 50:
        _messages.append((status, (message or b"")[:200].decode(errors="replace")))


CB = Callbacks(LOGGER(_log), ALLOC(C.cast(libc.calloc, C.c_void_p).value),
               FREE(C.cast(libc.free, C.c_void_p).value), STEPFIN(), None)


class Runner(BaseRunner):
    STATE_FUNCS = ("fmi2GetFMUstate", "fmi2SetFMUstate", "fmi2FreeFMUstate",
                   "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate",
                   "fmi2DeSerializeFMUstate")
    ME_FUNCS = {"set_continuous_states": "fmi2SetContinuousStates",
                "get_derivatives": "fmi2GetDerivatives",
                "get_event_indicators": "fmi2GetEventIndicators",
                "get_continuous_states": "fmi2GetContinuousStates",
                "get_nominals": "fmi2GetNominalsOfContinuousStates"}

    def run(self, seq):
        """Returns a list of violations (empty = fine) and the statuses."""
        lib, m = self.lib, self.m
        violations, statuses = [], []
        kind = seq["kind"]
        guid = self.guid if seq.get("guid_ok", True) else "{00000000-bad-guid}"
        c = lib.fmi2Instantiate(b"fuzz", kind, guid.encode(), m["resources"].encode(),
                                C.byref(CB), 0,
                                int(seq.get("logging", 0)))
        if not c:
            if seq.get("guid_ok", True) and kind in (0, 1):
                violations.append([-1, "instantiate", "NULL for a valid GUID and type"])
            return violations, statuses
        q = Seq()        # Error state, current time, FMU states and their serializations
        try:
            for i, (name, a) in enumerate(expand(seq["calls"])):
                finite = []   # ctypes arrays whose values must be finite on OK
                st = None
                if name == "setup_experiment":
                    st = lib.fmi2SetupExperiment(c, a[0], a[1], a[2], a[3], a[4])
                    if st in (OK, WARNING):
                        q.t_cur = a[2]
                elif name == "enter_init":
                    st = lib.fmi2EnterInitializationMode(c)
                elif name == "exit_init":
                    st = lib.fmi2ExitInitializationMode(c)
                elif name == "terminate":
                    st = lib.fmi2Terminate(c)
                elif name == "reset":
                    st = lib.fmi2Reset(c)
                    if st == OK:
                        q.errored, q.t_cur = False, 0.0
                elif name == "cancel_step":
                    st = lib.fmi2CancelStep(c)
                elif name == "set_debug_logging":
                    cats = [s.encode() for s in a[1]]
                    st = lib.fmi2SetDebugLogging(c, a[0], len(cats), arr(C.c_char_p, cats))
                elif name in ("get_real", "get_integer", "get_boolean", "get_string"):
                    vrs = [self.vr(v) for v in a]
                    ct = {"get_real": C.c_double, "get_string": C.c_char_p}.get(name, C.c_int)
                    out = (ct * max(len(vrs), 1))()
                    f = {"get_real": lib.fmi2GetReal, "get_integer": lib.fmi2GetInteger,
                         "get_boolean": lib.fmi2GetBoolean, "get_string": lib.fmi2GetString}[name]
                    st = f(c, arr(C.c_uint, vrs), len(vrs), out)
                    if name == "get_real":
                        finite.append(out[:len(vrs)])
                elif name == "set_real":
                    vrs = [self.vr(v) for v, _ in a]
                    st = lib.fmi2SetReal(c, arr(C.c_uint, vrs), len(vrs),
                                         arr(C.c_double, [x for _, x in a]))
                elif name in ("set_integer", "set_boolean"):
                    vrs = [self.vr(v) for v, _ in a]
                    f = lib.fmi2SetInteger if name == "set_integer" else lib.fmi2SetBoolean
                    st = f(c, arr(C.c_uint, vrs), len(vrs), arr(C.c_int, [x for _, x in a]))
                elif name == "set_string":
                    vrs = [self.vr(v) for v in a]
                    st = lib.fmi2SetString(c, arr(C.c_uint, vrs), len(vrs),
                                           arr(C.c_char_p, [b"x"] * len(vrs)))
                elif name == "do_step":
                    t = q.t_cur if a[0] is None else a[0]
                    st = lib.fmi2DoStep(c, t, a[1], a[2])
                    if st in (OK, WARNING):
                        q.t_cur = t + a[1]
                elif name == "sliver":
                    st = sliver_call(lambda c_, t, h: lib.fmi2DoStep(c_, t, h, 1), self.f, c,
                                     a, q, i, violations,
                                     lambda n, s_: check(i, n, s_, [], q, ALLOWED_IN_ERROR,
                                                         violations, 2))
                elif name == "set_input_derivatives":
                    vrs = [self.vr(v) for v, _, _ in a]
                    st = lib.fmi2SetRealInputDerivatives(
                        c, arr(C.c_uint, vrs), len(vrs), arr(C.c_int, [o for _, o, _ in a]),
                        arr(C.c_double, [x for _, _, x in a]))
                elif name == "get_output_derivatives":
                    vrs = [self.vr(v) for v, _ in a]
                    out = (C.c_double * max(len(vrs), 1))()
                    st = lib.fmi2GetRealOutputDerivatives(
                        c, arr(C.c_uint, vrs), len(vrs), arr(C.c_int, [o for _, o in a]), out)
                    finite.append(out[:len(vrs)])
                elif name in STATE_CALLS:
                    st = state_call(self.f, c, name, a, q, i, violations)
                elif name == "directional_derivative":
                    unk, kn, dv = a
                    u = [self.vr(v) for v in unk]
                    k = [self.vr(v) for v in kn]
                    out = (C.c_double * max(len(u), 1))()
                    st = lib.fmi2GetDirectionalDerivative(
                        c, arr(C.c_uint, u), len(u), arr(C.c_uint, k), len(k),
                        arr(C.c_double, (dv * (len(k) + 1))[:len(k)] or [0.0]), out)
                    if all(math.isfinite(x) for x in dv):
                        finite.append(out[:len(u)])
                elif name in ("get_status", "get_real_status", "get_integer_status",
                              "get_boolean_status", "get_string_status"):
                    ct = {"get_real_status": C.c_double,
                          "get_string_status": C.c_char_p}.get(name, C.c_int)
                    v = ct()
                    f = getattr(lib, "fmi2Get" + "".join(
                        w.capitalize() for w in name.split("_")[1:-1]) + "Status")
                    st = f(c, a[0], C.byref(v))
                # ---- Model Exchange
                elif name == "enter_event_mode":
                    st = lib.fmi2EnterEventMode(c)
                elif name == "new_discrete_states":
                    st = lib.fmi2NewDiscreteStates(c, C.byref(EventInfo()))
                elif name == "enter_ct_mode":
                    st = lib.fmi2EnterContinuousTimeMode(c)
                elif name == "completed_integrator_step":
                    e1, e2 = C.c_int(), C.c_int()
                    st = lib.fmi2CompletedIntegratorStep(c, a[0], C.byref(e1), C.byref(e2))
                elif name == "set_time":
                    st = lib.fmi2SetTime(c, a[0])
                elif name in ME_ARRAY_CALLS or name.startswith("set_continuous_states"):
                    st = me_array_call(self.me, c, name, a, m["nx"], finite)
                else:
                    raise ValueError("unknown call " + name)

                statuses.append(st)
                check(i, name, st, finite, q, ALLOWED_IN_ERROR, violations, 2)
        finally:
            free_states(self.f, c, q)
            lib.fmi2FreeInstance(c)
        return violations, statuses


if __name__ == "__main__":
    main(sys.argv, load, Runner, _messages)
