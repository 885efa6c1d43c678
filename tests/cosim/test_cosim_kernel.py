"""The master's compiled stepping loop (cosim/kernel.c) against its Python loop, and
advance() (continuing a run) against one run to the same time.

The compiled loop promises bitwise the results of the Python loop: same FMI calls in
the same order, same float expressions.  These tests compare every recorded value
exactly, over the configurations that build different operation lists."""
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from mountfmi.cosim import CosimError, Master, quarter_car
from mountfmi.cosim import kernel as K
from mountfmi.excitation import Excitation, Sine

FMUS = Path(__file__).resolve().parents[2] / "fmus"

needs_kernel = pytest.mark.skipif(K.load() is None, reason=f"kernel: {K.status()}")


def _run(kind, kernel, stop=3.0, record=("body.s", "body.v", "mount.f_a", "mount.mount.s_node"), base=None,
         **opts):
    a = quarter_car("series", kind, fmu_dir=FMUS, base=base or Sine(1e-3, 2.0))
    with Master(a, kernel=kernel, **opts) as m:
        return m.run(stop, record=list(record), record_interval=opts.get("step", 1e-3) * 2)


@needs_kernel
@pytest.mark.parametrize("kind", ["stitched", "stitched-external"])
@pytest.mark.parametrize("extrapolation", [0, 1, "max"])
@pytest.mark.parametrize("algorithm", ["gauss-seidel", "jacobi"])
def test_compiled_loop_is_bitwise_the_python_loop(kind, extrapolation, algorithm):
    rec = ("body.s", "body.v", "mount.f_a", "mount.mount.s_node")   # coupling outputs and a recorded extra
    kw = dict(extrapolation=extrapolation, algorithm=algorithm, step=1e-3)
    a = _run(kind, "python", record=rec, **kw)
    b = _run(kind, "c", record=rec, **kw)
    assert np.array_equal(a.t, b.t)
    for name in rec:
        assert np.array_equal(a[name], b[name]), name
    assert a.stats.steps == b.stats.steps and a.stats.fmi_calls == b.stats.fmi_calls


@needs_kernel
@pytest.mark.parametrize("consistent", [True, False])
def test_compiled_loop_off_grid_stop_and_inconsistent_outputs(consistent):
    kw = dict(extrapolation=1, step=1e-3, consistent_outputs=consistent)
    a = _run("stitched-external", "python", stop=1.0005, record=("body.s",), **kw)
    b = _run("stitched-external", "c", stop=1.0005, record=("body.s",), **kw)
    assert a.t[-1] == b.t[-1] == 1.0005
    assert np.array_equal(a["body.s"], b["body.s"])


class _NaNAfter(Excitation):
    """A sine that turns NaN after t_bad: the mount FMU must refuse the input."""
    band_hz = (1.0, 1.0)

    def __init__(self, t_bad):
        self.t_bad = t_bad
        self.sine = Sine(1e-3, 1.0)

    def _nth(self, t, n):
        v = np.array(self.sine.derivatives(t, n)[n], dtype=float)
        v[np.asarray(t) > self.t_bad] = np.nan
        return v


@pytest.mark.parametrize("kernel", ["python", "c"])
def test_fmu_failure_inside_the_loop_names_component_call_and_time(kernel):
    if kernel == "c" and K.load() is None:
        pytest.skip(K.status())
    a = quarter_car("series", "stitched-external", fmu_dir=FMUS, base=_NaNAfter(0.25))
    with Master(a, step=0.01, kernel=kernel) as m:
        with pytest.raises(CosimError) as ei:
            m.run(1.0, record=["body.s"])
    e = ei.value
    assert e.component == "mount" and e.call == "fmi2SetReal"
    assert e.time == pytest.approx(0.26)
    assert "not finite" in e.fmu_message or "NaN" in e.fmu_message or e.fmu_message


@pytest.mark.parametrize("kernel", ["python", "c"])
def test_advance_in_pieces_equals_one_run(kernel):
    if kernel == "c" and K.load() is None:
        pytest.skip(K.status())
    a = quarter_car("series", "stitched", fmu_dir=FMUS, base=Sine(1e-3, 3.0))
    h = 1e-3
    with Master(a, step=h, extrapolation="max", kernel=kernel) as m:
        whole = m.run(2.0, record=["body.s"], record_interval=h)
    with Master(a, step=h, extrapolation="max", kernel=kernel) as m:
        parts = [m.advance(0.5, record=["body.s"], record_interval=h)]
        assert m.time == pytest.approx(0.5)
        for stop in (0.75, 1.5, 2.0):
            r = m.advance(stop, record=["body.s"], record_interval=h)
            assert r.t[0] == parts[-1].t[-1]          # starts at the current point
            parts.append(r)
    t = np.concatenate([parts[0].t] + [p.t[1:] for p in parts[1:]])
    y = np.concatenate([parts[0]["body.s"]] + [p["body.s"][1:] for p in parts[1:]])
    assert np.array_equal(t, whole.t)
    assert np.array_equal(y, whole["body.s"])   # no external signal: no chunk effects


def test_advance_after_a_step_change_and_errors():
    a = quarter_car("series", "stitched", fmu_dir=FMUS, base=Sine(1e-3, 1.0))
    with Master(a, step=1e-3) as m:
        assert m.time is None
        m.advance(0.1)
        m.step = 2e-3
        r = m.advance(0.2, record=["body.s"])
        assert r.t[0] == pytest.approx(0.1) and r.t[-1] == 0.2
        assert np.allclose(np.diff(r.t), 2e-3)
        with pytest.raises(ValueError, match="after the current time"):
            m.advance(0.15)
        m.reset()
        assert m.time is None
        assert m.advance(0.01).t[0] == 0.0     # a new run after reset
    with pytest.raises(ValueError, match="kernel must be"):
        Master(a, kernel="fortran")


def test_kernel_can_be_disabled(monkeypatch):
    monkeypatch.setattr(K, "_lib", None)
    monkeypatch.setattr(K, "_status", "not loaded")
    monkeypatch.setenv("MOUNTFMI_KERNEL", "python")
    assert K.load() is None and "disabled" in K.status()
    a = quarter_car("series", "stitched", fmu_dir=FMUS, base=Sine(1e-3, 1.0))
    with pytest.raises(RuntimeError, match="disabled"):
        Master(a, kernel="c")
    with Master(a, step=1e-3) as m:        # auto: the Python loop
        assert m._klib is None
        assert m.run(0.01, record=["body.s"]).t[-1] == 0.01


def _fresh_kernel_state(monkeypatch, tmp_path):
    monkeypatch.setattr(K, "_lib", None)
    monkeypatch.setattr(K, "_status", "not loaded")
    monkeypatch.delenv("MOUNTFMI_KERNEL", raising=False)
    monkeypatch.setenv("MOUNTFMI_CACHE", str(tmp_path))


@needs_kernel
def test_kernel_cache_is_built_and_a_damaged_entry_rebuilt(monkeypatch, tmp_path):
    _fresh_kernel_state(monkeypatch, tmp_path)
    assert K.load() is not None
    [so] = list(tmp_path.glob("kernel-*.so"))
    so.unlink()       # the loaded library keeps its inode: never rewrite it in place
    so.write_bytes(b"not an ELF file")          # damaged cache entry
    # a new process (this one has the path loaded: dlopen would not look at the file)
    code = "from mountfmi.cosim import kernel as K; K.load(); print(K.status())"
    env = {**os.environ, "PYTHONPATH": str(Path(K.__file__).parents[2])}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env=env, timeout=120)
    assert out.returncode == 0 and out.stdout.startswith("compiled"), out.stderr
    assert so.read_bytes()[:4] == b"\x7fELF"


def test_no_compiler_means_the_python_loop(monkeypatch, tmp_path):
    _fresh_kernel_state(monkeypatch, tmp_path)
    monkeypatch.setenv("PATH", str(tmp_path))    # no cc, no gcc
    monkeypatch.delenv("CC", raising=False)
    assert K.load() is None
    assert "no C compiler" in K.status()
    a = quarter_car("series", "stitched", fmu_dir=FMUS, base=Sine(1e-3, 1.0))
    with Master(a, step=1e-3) as m:
        assert m._klib is None and m.run(0.01).t[-1] == 0.01


@pytest.mark.skipif(not (FMUS / "fmi3").is_dir(), reason="no fmus/fmi3")
@needs_kernel
@pytest.mark.parametrize("kind", ["stitched", "stitched-external"])
@pytest.mark.parametrize("extrapolation", [0, 1, "max"])
def test_fmi3_units_in_the_compiled_loop_are_bitwise_the_python_loop(kind, extrapolation):
    out = {}
    for kernel in ("python", "c"):
        a = quarter_car("series", kind, fmu_dir=FMUS / "fmi3", base=Sine(1e-3, 2.0))
        with Master(a, step=1e-3, extrapolation=extrapolation, kernel=kernel) as m:
            assert (m._klib is not None) == (kernel == "c")
            out[kernel] = m.run(1.0, record=["body.s", "mount.f_a"], record_interval=2e-3)
    assert np.array_equal(out["python"].t, out["c"].t)
    for name in ("body.s", "mount.f_a"):
        assert np.array_equal(out["python"][name], out["c"][name]), name


def test_advance_after_a_failure_starts_a_fresh_run():
    a = quarter_car("series", "stitched-external", fmu_dir=FMUS, base=_NaNAfter(0.25))
    with Master(a, step=0.01) as m:
        with pytest.raises(CosimError):
            m.advance(1.0)
        assert m.time is None
        a.external_inputs[0].signal.t_bad = 1e9        # the signal is fine now
        r = m.advance(0.5, record=["body.s"])
        assert r.t[0] == 0.0 and r.t[-1] == 0.5 and np.isfinite(r["body.s"]).all()


@pytest.mark.skipif(not (FMUS / "fmi3").is_dir(), reason="no fmus/fmi3")
@pytest.mark.parametrize("kind", ["stitched", "stitched-external"])
def test_fmi3_held_inputs_get_step_means_second_order(kind):
    """FMI 3 CS holds inputs over a step: with extrapolation 1/"max" the master holds
    them at step means (interpolation mean for sources that stepped before, two-point
    extrapolation mean for later ones), which makes the 3-FMU coupling second order;
    extrapolation 0 keeps the classic first-order zero-order hold.  External signals
    (stitched-external) are held at the mean of their cubic Taylor polynomial."""
    from mountfmi.closedform import transmissibility
    f = 10.0
    exact = transmissibility("series", f)

    def error(extrapolation, h):
        a = quarter_car("series", kind, fmu_dir=FMUS / "fmi3", base=Sine(1e-3, f))
        with Master(a, step=h, extrapolation=extrapolation) as m:
            r = m.run(3.5, record=["body.s"])
        sel = r.t > 2.5
        w = 2 * np.pi * f
        basis = np.column_stack([np.sin(w * r.t[sel]), np.cos(w * r.t[sel]),
                                 np.ones(int(sel.sum()))])
        # Sine(A, f) = A sin(w t): phasor A; the body's from the fit
        y = complex(*np.linalg.lstsq(basis, r["body.s"][sel], rcond=None)[0][:2])
        return abs(y / 1e-3 / exact - 1)

    e0 = [error(0, h) for h in (2e-3, 1e-3)]
    e2 = [error("max", h) for h in (2e-3, 1e-3)]
    assert 1.8 < e0[0] / e0[1] < 2.2          # first order
    assert e2[0] / e2[1] > 3.5                # second order
    assert e2[1] < 2e-3 < e0[1]               # measured: 1.4e-3 vs 3.3e-2
