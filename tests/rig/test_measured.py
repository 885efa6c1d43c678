"""Measured transmissibilities in and out (mountfmi.rig.measured): CSV and UFF dataset 58.

Round trips through real files (UFF written by pyuff, ASCII and binary, as Test.Lab
exports), the column/format variants the CSV reader accepts, dataset selection in a
UFF file with several functions, and clear errors for files that cannot be used.
"""
import numpy as np
import pytest

from mountfmi.rig import measured
from mountfmi.estimate import FRF
from mountfmi.rig.hammer import transmissibility

F = np.arange(5.0, 200.0 + 1e-9, 0.5)


def _frf(s_real=2.0, coherence=True):
    H = transmissibility("series", F, s_real=s_real)
    coh = np.clip(1 - 0.3 * (F / 200) ** 2, 0, 1) if coherence else None
    return FRF(F, H, coh, "test", None, s_real)


def _same(a: FRF, b: FRF, rtol=1e-10):
    assert np.allclose(a.frequency_hz, b.frequency_hz, rtol=1e-12, atol=0)
    assert np.max(np.abs(a.response / b.response - 1)) < rtol
    if b.coherence is None:
        assert a.coherence is None
    else:
        assert np.allclose(a.coherence, b.coherence, rtol=rtol, atol=1e-12)
    assert a.s_real == pytest.approx(b.s_real)


# --------------------------------------------------------------------------- CSV

@pytest.mark.parametrize("coherence", [True, False])
def test_csv_round_trip(tmp_path, coherence):
    frf = _frf(coherence=coherence)
    path = tmp_path / "t.csv"
    measured.write_csv(path, frf, extra={"model_magnitude": np.abs(frf.response)},
                       meta={"source": "test"})
    text = path.read_text()
    assert text.startswith("# s_real: 2.0\n")
    assert "frequency_hz,magnitude,phase_deg" in text
    back = measured.read_csv(path)
    _same(back, frf)
    assert measured.read(path).s_real == 2.0
    assert measured.read_csv(path, s_real=0.0).s_real == 0.0


def test_csv_phase_is_unwrapped(tmp_path):
    H = transmissibility("series", F) * np.exp(-2j * np.pi * F * 0.01)   # plus a delay
    path = tmp_path / "t.csv"
    measured.write_csv(path, FRF(F, H))
    ph = np.loadtxt(path, delimiter=",", comments="#", skiprows=2, usecols=2)
    assert ph[-1] < -720.0 and np.all(np.abs(np.diff(ph)) < 20)
    assert np.allclose(measured.read_csv(path).response, H, rtol=1e-10)


def test_csv_variants(tmp_path):
    H = transmissibility("parallel", F)
    mag, ph = np.abs(H), np.angle(H)
    # no header: frequency, magnitude, phase in degrees, coherence
    p = tmp_path / "plain.txt"
    np.savetxt(p, np.column_stack([F, mag, np.degrees(ph), np.full(F.size, 0.9)]))
    a = measured.read_csv(p)
    assert np.allclose(a.response, H, rtol=1e-9) and np.allclose(a.coherence, 0.9)
    # semicolon, dB and radians, other header names, a comment line
    p = tmp_path / "db.csv"
    with open(p, "w") as fh:
        fh.write("# exported by hand\nFreq;Magnitude_dB;Phase_rad;Coh\n")
        for row in zip(F, 20 * np.log10(mag), ph, np.full(F.size, 0.5)):
            fh.write(";".join(f"{x:.15g}" for x in row) + "\n")
    b = measured.read_csv(p)
    assert np.allclose(b.response, H, rtol=1e-9) and np.allclose(b.coherence, 0.5)
    # real and imaginary parts, tab separated, no coherence
    p = tmp_path / "reim.tsv"
    with open(p, "w") as fh:
        fh.write("frequency\treal\timag\n")
        for row in zip(F, H.real, H.imag):
            fh.write("\t".join(f"{x:.15g}" for x in row) + "\n")
    c = measured.read_csv(p)
    assert np.allclose(c.response, H, rtol=1e-9) and c.coherence is None


@pytest.mark.parametrize("text,needle", [
    ("frequency,magnitude\n1,1\n2,1\n", "no phase column"),
    ("f,phase_deg\n1,0\n2,0\n", "no magnitude"),
    ("magnitude,phase_deg\n1,0\n", "no frequency column"),
    ("f,mag,phase\n2,1,0\n1,1,0\n", "strictly increasing"),
    ("f,mag,phase,coherence\n1,1,0,1.5\n2,1,0,0.5\n", "coherence outside"),
    ("f,mag,phase\n1,1,0\n2,x,0\n", "not numeric"),
    ("1,1\n2,1\n", "at least 3 columns"),
    ("# only a comment\n", "no data"),
])
def test_csv_errors(tmp_path, text, needle):
    p = tmp_path / "bad.csv"
    p.write_text(text)
    with pytest.raises(ValueError, match=needle):
        measured.read_csv(p)


# --------------------------------------------------------------------------- UFF

pyuff = pytest.importorskip("pyuff")


@pytest.mark.parametrize("binary", [False, True])
def test_uff_round_trip(tmp_path, binary):
    frf = _frf()
    path = tmp_path / "t.uff"
    measured.write_uff(path, frf, binary=binary)
    sets = pyuff.UFF(str(path)).read_sets()
    assert [d["func_type"] for d in sets] == [4, 6]
    assert sets[0]["ordinate_spec_data_type"] == 12 == sets[0]["orddenom_spec_data_type"]
    assert sets[0]["abscissa_spec_data_type"] == 18 and sets[0]["abscissa_spacing"] == 1
    back = measured.read_uff(path)
    _same(back, frf, rtol=1e-9)
    # writing again replaces the file instead of appending to it
    measured.write_uff(path, frf, binary=binary)
    assert len(pyuff.UFF(str(path)).read_sets()) == 2


def test_uff_uneven_abscissa_and_no_coherence(tmp_path):
    f = np.geomspace(10, 100, 50)
    frf = FRF(f, transmissibility("parallel", f), None, "log grid", None, 0.0)
    path = tmp_path / "log.uff"
    measured.write_uff(path, frf)            # uneven: binary (doubles) by default
    back = measured.read_uff(path)
    _same(back, frf, rtol=1e-9)
    assert pyuff.UFF(str(path)).read_sets(0)["abscissa_spacing"] == 0


def _testlab_like_file(path):
    """Several functions in one file, as a Test.Lab export: an autopower (type 2), two
    FRFs (response nodes 2 and 3 against the base, node 1), and the coherence of each."""
    f = F
    T2 = transmissibility("series", f)
    T3 = transmissibility("parallel", f)
    common = dict(binary=0, ref_node=1, ref_dir=3, rsp_dir=3, x=f, abscissa_spacing=1,
                  abscissa_spec_data_type=18, orddenom_spec_data_type=0)
    sets = [
        pyuff.prepare_58(func_type=2, rsp_node=1, data=np.abs(T2) ** 2, id1="Autopower base",
                         ordinate_spec_data_type=12, **common),
        pyuff.prepare_58(func_type=4, rsp_node=3, data=T3, id1="FRF 3:+Z/1:+Z",
                         ordinate_spec_data_type=12, **{**common, "orddenom_spec_data_type": 12}),
        pyuff.prepare_58(func_type=4, rsp_node=2, data=T2, id1="FRF 2:+Z/1:+Z",
                         ordinate_spec_data_type=12, **{**common, "orddenom_spec_data_type": 12}),
        pyuff.prepare_58(func_type=6, rsp_node=2, data=np.full(f.size, 0.8), id1="Coherence 2",
                         ordinate_spec_data_type=0, **common),
        pyuff.prepare_58(func_type=6, rsp_node=3, data=np.full(f.size, 0.6), id1="Coherence 3",
                         ordinate_spec_data_type=0, **common),
    ]
    pyuff.UFF(str(path)).write_sets(sets, mode="add")
    return T2, T3


def test_uff_selects_the_frf_and_its_coherence(tmp_path):
    path = tmp_path / "testlab.uff"
    T2, T3 = _testlab_like_file(path)
    first = measured.read_uff(path)                     # the first FRF: node 3
    assert np.allclose(first.response, T3, rtol=1e-9) and np.allclose(first.coherence, 0.6)
    assert "FRF 3" in first.method and first.s_real == 0.0
    two = measured.read_uff(path, rsp_node=2)
    assert np.allclose(two.response, T2, rtol=1e-9) and np.allclose(two.coherence, 0.8)
    by_index = measured.read_uff(path, index=2)
    assert np.allclose(by_index.response, T2, rtol=1e-9)
    with pytest.raises(ValueError, match="function type 2"):
        measured.read_uff(path, index=0)
    with pytest.raises(ValueError, match="no dataset 58 of function type 4"):
        measured.read_uff(path, rsp_node=7)
    with pytest.raises(ValueError, match="out of range"):
        measured.read_uff(path, index=9)


def test_uff_errors(tmp_path):
    path = tmp_path / "real.uff"
    d = pyuff.prepare_58(binary=0, func_type=4, rsp_node=2, rsp_dir=3, ref_node=1, ref_dir=3,
                         data=np.abs(transmissibility("series", F)), x=F, abscissa_spacing=1,
                         abscissa_spec_data_type=18, ordinate_spec_data_type=12,
                         orddenom_spec_data_type=12)
    pyuff.UFF(str(path)).write_sets([d], mode="add")
    with pytest.raises(ValueError, match="real values"):
        measured.read_uff(path)
    junk = tmp_path / "junk.uff"
    junk.write_text("this is not a universal file\n")
    with pytest.raises(ValueError):
        measured.read_uff(junk)
    with pytest.raises(FileNotFoundError):
        measured.read_uff(tmp_path / "missing.uff")
