"""What the FMI 2 and FMI 3 fuzz workers share: the sequence shorthand, the FMU-state
calls (the same C signatures in both versions), the per-call oracle and the batch loop."""

import ctypes as C
import json
import math

OK, WARNING, DISCARD, ERROR = range(4)
ALLOWED_STATUS = {OK, WARNING, DISCARD, ERROR}
STATE_CALLS = {"get_fmustate", "set_fmustate", "free_fmustate", "serialized_size",
               "serialize", "deserialize"}


def arr(ctype, values):
    return (ctype * max(len(values), 1))(*values)


def expand(calls):
    """["roundtrip", [mutation, pos]] = get, serialize, (mutate,) deserialize, set state."""
    out = []
    for name, a in calls:
        if name == "roundtrip":
            out += [["get_fmustate", [0]], ["serialize", [0, 0]],
                    ["deserialize", [0, a[0], a[1], 1]], ["set_fmustate", [1]]]
        else:
            out.append([name, a])
    return out


class Seq:
    """The oracle's view of one instance: Error state and current time, with the FMU
    states taken so far (slot -> (pointer, errored, t)) and their serializations."""

    def __init__(self):
        self.errored, self.t_cur = False, 0.0
        self.snaps, self.blobs = {}, {}


def state_call(f, c, name, a, s, i, violations):
    """One FMU-state call; f: get, set, free, size, serialize, deserialize (ctypes)."""
    snaps, blobs = s.snaps, s.blobs
    if name == "get_fmustate":
        p = C.c_void_p(snaps[a[0]][0]) if a[0] in snaps else C.c_void_p()
        st = f["get"](c, C.byref(p))
        if st in (OK, WARNING) and p.value:
            snaps[a[0]] = (p.value, s.errored, s.t_cur)
    elif name == "set_fmustate":
        if a[0] in snaps:
            p, e, t = snaps[a[0]]
            st = f["set"](c, C.c_void_p(p))
            if st in (OK, WARNING):
                s.errored, s.t_cur = e, t
        else:
            st = f["set"](c, None)
    elif name == "free_fmustate":
        p = C.c_void_p(snaps[a[0]][0]) if a[0] in snaps else C.c_void_p()
        st = f["free"](c, C.byref(p))
        if st in (OK, WARNING) and a[0] in snaps:
            del snaps[a[0]]
    elif name == "serialized_size":
        n = C.c_size_t(0)
        st = f["size"](c, C.c_void_p(snaps[a[0]][0]) if a[0] in snaps else None, C.byref(n))
    elif name == "serialize":
        slot, delta = a
        if slot in snaps:
            p, e, t = snaps[slot]
            n = C.c_size_t(0)
            st = f["size"](c, C.c_void_p(p), C.byref(n))
            if st == OK:
                size = max(0, n.value + delta)   # delta < 0: too small a buffer
                buf = C.create_string_buffer(max(size, 1))
                st = f["serialize"](c, C.c_void_p(p), buf, size)
                if st in (OK, WARNING):
                    blobs[slot] = (buf.raw[:size], e, t)
        else:
            st = f["serialize"](c, None, C.create_string_buffer(8), 8)
    else:  # deserialize
        slot, mutation, pos, into = a
        if slot in blobs:
            data, e, t = blobs[slot]
            data = bytearray(data)
            if mutation == "flip" and data:
                data[pos % len(data)] ^= 1 << (pos % 8)
            elif mutation == "truncate":
                data = data[:pos % max(len(data), 1)]
            elif mutation == "extend":
                data += b"\0" * (1 + pos % 16)
        else:
            data, e, t = bytearray(b"\x01" * (pos % 300)), None, None
            mutation = "garbage"
        p = C.c_void_p(snaps[into][0]) if into in snaps else C.c_void_p()
        st = f["deserialize"](c, bytes(data), len(data), C.byref(p))
        if st in (OK, WARNING) and p.value:
            if mutation != "none":
                violations.append([i, name, "corrupted/garbage serialized state (%s) "
                                   "accepted with status %d" % (mutation, st)])
            snaps[into] = (p.value, e, t)
    return st


def sliver_call(do_step, f, c, a, s, i, violations, check_sub):
    """["sliver", [rel, h]]: a legal communication step of rel * max(1, |t|) (rel from
    1e-300 to 1e-13: the float-rounding remainder an importer's time arithmetic leaves,
    e.g. 1.1e-16 at t = 0.3), then an ordinary step h (1e-3 .. 0.05) from there.

    The oracle is differential, so that it holds whatever the sequence did before: from
    an FMU state taken first, the ordinary step h is tried without the sliver and the
    state restored; if that step succeeds (status OK), the sliver must succeed and the
    same step after it must too -- a legal sliver never makes a later step fail.
    do_step(c, t, h) calls the version's DoStep; check_sub(name, status) applies the
    per-call oracle to each call made.  Returns the status of the last call."""
    rel, h = a
    t = s.t_cur
    sliver = rel * max(1.0, abs(t)) if math.isfinite(t) else math.nan
    probe = None
    if not s.errored and math.isfinite(t) and 0 < sliver < 1e-12 * max(1.0, abs(t)):
        p = C.c_void_p()
        st = f["get"](c, C.byref(p))
        check_sub("get_fmustate", st)
        if st == OK and p.value:
            probe = do_step(c, t, h)
            check_sub("do_step", probe)
            st = f["set"](c, p)
            check_sub("set_fmustate", st)
            f["free"](c, C.byref(p))
            if st != OK:
                return st
            s.errored, s.t_cur = False, t
    st = do_step(c, t, sliver)
    check_sub("do_step", st)
    if st not in (OK, WARNING):
        if probe == OK:
            violations.append([i, "sliver", "a legal sliver step of %r at t=%r refused "
                               "(status %d) where doStep(%r) from the same state succeeded"
                               % (sliver, t, st, h)])
        return st
    s.t_cur = t + sliver
    st = do_step(c, s.t_cur, h)
    check_sub("do_step", st)
    if st in (OK, WARNING):
        s.t_cur += h
    if probe == OK and st != OK:
        violations.append([i, "sliver", "doStep(%r, %r) refused (status %d) after a legal "
                           "sliver step of %r at t=%r; without the sliver, from the same "
                           "state, it succeeded" % (t + sliver, h, st, sliver, t)])
    return st


def free_states(f, c, s):
    for p, _, _ in list(s.snaps.values()):
        q = C.c_void_p(p)
        f["free"](c, C.byref(q))


def check(i, name, st, finite, s, allowed_in_error, violations, version):
    """The oracle for one call: a defined status, finite values with OK, and after an
    Error only the calls allowed in the Error state accepted."""
    if st not in ALLOWED_STATUS:
        violations.append([i, name, "status %r" % st])
    if st == OK:
        for vals in finite:
            if not all(math.isfinite(x) for x in vals):
                violations.append([i, name, "non-finite value with fmi%dOK: %r"
                                   % (version, vals)])
    if s.errored and name not in allowed_in_error and st != ERROR:
        violations.append([i, name, "accepted (status %d) in the Error state" % st])
    if st == ERROR:
        s.errored = True


def main(argv, load, make_runner, messages):
    """python <worker> <batch.json> <result.json>: run every sequence, write the results
    (the progress file names the sequence a crash or hang happened in)."""
    batch_path, result_path = argv[1], argv[2]
    with open(batch_path) as f:
        batch = json.load(f)
    runner = make_runner(load(batch["so"]), batch["guid"], batch["model"])
    results = []
    with open(result_path + ".progress", "w") as prog:
        for k, seq in enumerate(batch["sequences"]):
            prog.write("%d\n" % k)
            prog.flush()
            del messages[:]
            violations, statuses = runner.run(seq)
            results.append({"violations": violations, "n_calls": len(statuses),
                            "statuses": statuses,
                            "messages": list(messages) if violations else []})
    with open(result_path, "w") as f:
        json.dump(results, f)


ME_ARRAY_CALLS = {"get_derivatives", "get_event_indicators", "get_continuous_states",
                  "get_nominals"}


def me_array_call(f, c, name, a, nx, finite):
    """set_continuous_states (random or exactly nx values) and the array getters (nx plus
    an offset): f maps those call names to the version's functions."""
    if name in ("set_continuous_states", "set_continuous_states_nx"):
        xs = a if name == "set_continuous_states" else ((a or [0.0]) * (nx + 1))[:nx]
        return f["set_continuous_states"](c, arr(C.c_double, xs), len(xs))
    n = max(nx + a[0], 0)
    out = (C.c_double * max(n, 1))()
    st = f[name](c, out, n)
    finite.append(out[:n])
    return st


class BaseRunner:
    """One worker's FMU: the library, its GUID / instantiation token, the model facts,
    and the version's FMU-state and ME-array functions (STATE_FUNCS, ME_FUNCS: the C
    names in the order / under the keys state_call and me_array_call use)."""

    STATE_FUNCS = ()   # get, set, free, size, serialize, deserialize
    ME_FUNCS = {}      # set_continuous_states, get_derivatives, ... -> C name

    def __init__(self, lib, token, model):
        self.lib, self.token, self.m = lib, token, model
        self.guid = token
        self.f = dict(zip(("get", "set", "free", "size", "serialize", "deserialize"),
                          (getattr(lib, n) for n in self.STATE_FUNCS)))
        self.me = {k: getattr(lib, n) for k, n in self.ME_FUNCS.items()}

    def vr(self, a):
        """["v", i] = the i-th value reference (modulo their number), likewise "i" inputs,
        "p" parameters, "o" outputs, "s" states, "d" derivatives; ["x", n] = raw n."""
        kind, n = a
        if kind == "x":
            return n & 0xFFFFFFFF
        pool = {"v": "vrs", "i": "inputs", "p": "parameters", "o": "outputs", "s": "states",
                "d": "derivatives"}[kind]
        pool = self.m[pool] or self.m["vrs"]
        return pool[n % len(pool)]
