"""Bounded, normalised reading of SSP files (issue #16, item 4, for .ssp as for .fmu).

`read_ssp`, `parameter_set` and `validate_ssd` open an SSP through the same limits and name
rules as `fmu.open_fmu`: a zip bomb, a huge SystemStructure.ssd, an entry or a component
source with '..', duplicates once names are normalised, links, other compression methods
-- each refused with one line (SSPError, an AssemblyError) naming the SSP file, from the
central directory where the archive says what it is, while inflating where it lies.  The
FMUs go into the process's own extraction folder (fmu.scratch_dir), not a leaked
$TMPDIR/mountfmi-ssp-* folder.
"""
import os
import resource
import struct
import subprocess
import sys
import time
import zipfile
import zlib
from pathlib import Path

import pytest

from mountfmi import fmu
from mountfmi.cosim import AssemblyError, quarter_car
from mountfmi.cosim.ssp import SSPError, parameter_set, read_ssp, validate_ssd, write_ssp

REPO = Path(__file__).resolve().parents[2]
FMUS = REPO / "fmus"
MiB = 2**20


# ------------------------------------------------------------------ archives by hand

def member(name, content=b"", *, data=None, declared=None, crc=None, method=8, mode=0o100644):
    """One entry: `content` deflated unless `data` (the bytes as stored) is given;
    `declared` and `crc` override the header fields (lies)."""
    if data is None:
        if method == 8:
            c = zlib.compressobj(6, zlib.DEFLATED, -15)
            data = c.compress(content) + c.flush()
        else:
            data = content
    return {"name": name.encode(), "data": data, "method": method, "mode": mode,
            "size": len(content) if declared is None else declared,
            "crc": zlib.crc32(content) if crc is None else crc}


def raw_zip(path, members):
    """A zip written field by field (no zip64), so the headers can say what they like."""
    out, central = bytearray(), bytearray()
    for m in members:
        offset = len(out)
        out += struct.pack("<4sHHHHHIIIHH", b"PK\x03\x04", 20, 0, m["method"], 0, 0x21,
                           m["crc"], len(m["data"]), m["size"], len(m["name"]), 0)
        out += m["name"] + m["data"]
        central += struct.pack("<4sHHHHHHIIIHHHHHII", b"PK\x01\x02", 0x031E, 20, 0,
                               m["method"], 0, 0x21, m["crc"], len(m["data"]), m["size"],
                               len(m["name"]), 0, 0, 0, 0, m["mode"] << 16, offset)
        central += m["name"]
    n = len(members)
    eocd = struct.pack("<4sHHHHIIH", b"PK\x05\x06", 0, 0, n, n, len(central), len(out), 0)
    Path(path).write_bytes(bytes(out + central + eocd))
    return Path(path)


def deflated_zeros(n_mib):
    """A raw deflate stream of n_mib MiB of zeros (one flushed 1 MiB block repeated) and
    its CRC, built in milliseconds."""
    c = zlib.compressobj(9, zlib.DEFLATED, -15)
    block = c.compress(bytes(MiB)) + c.flush(zlib.Z_FULL_FLUSH)
    crc, zeros = 0, bytes(MiB)
    for _ in range(n_mib):
        crc = zlib.crc32(zeros, crc)
    return block * n_mib + zlib.compressobj(9, zlib.DEFLATED, -15).flush(), crc


@pytest.fixture(scope="module")
def good(tmp_path_factory):
    """A real SSP file (the stitched series quarter car) and its entries."""
    a = quarter_car("series", "stitched", params={"M": 300.0, "C": 800.0}, fmu_dir=FMUS)
    path = write_ssp(a, tmp_path_factory.mktemp("ssp") / "qc.ssp")
    with zipfile.ZipFile(path) as z:
        entries = [(i.filename, z.read(i)) for i in z.infolist()]
    return path, entries


def ssp_with(path, good, replace=None, extra=(), rename=None):
    """A copy of the good SSP: entries replaced ({name: member}), renamed, or added."""
    replace, rename = dict(replace or {}), dict(rename or {})
    ms = []
    for name, content in good[1]:
        if name in replace:
            ms.append(replace[name])
        else:
            ms.append(member(rename.get(name, name), content))
    return raw_zip(path, ms + list(extra))


def ssd_of(good):
    return dict(good[1])["SystemStructure.ssd"]


def refused(call, path, match):
    root = fmu._root
    before = sorted(p.name for p in root.iterdir()) if root is not None and root.is_dir() else []
    with pytest.raises(SSPError, match=match) as err:
        call(path)
    msg = str(err.value)
    assert isinstance(err.value, AssemblyError)
    assert Path(path).name in msg and "\n" not in msg, msg
    root = fmu._root
    after = sorted(p.name for p in root.iterdir()) if root is not None and root.is_dir() else []
    assert after == before, "a refused SSP left files behind"
    return msg


def peak_rss_mib():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


# ------------------------------------------------------------------ zip bombs

def test_zip_bomb_inside_an_ssp_is_refused_from_the_central_directory(tmp_path, good):
    # before: read_ssp read the whole 1 GiB resource into memory with z.read and wrote it
    data, crc = deflated_zeros(1024)
    p = ssp_with(tmp_path / "bomb.ssp", good, replace={
        "resources/SeriesMount.fmu": member("resources/SeriesMount.fmu", data=data,
                                            declared=1024 * MiB, crc=crc)})
    assert p.stat().st_size < 2 * MiB
    rss, t0 = peak_rss_mib(), time.monotonic()
    for call in (read_ssp, parameter_set):
        msg = refused(call, p, r"is 1024.0 MiB uncompressed, more than the limit of "
                               r"512.0 MiB \(MOUNTFMI_FMU_MAX_BYTES\)")
        assert "resources/SeriesMount.fmu" in msg
    assert time.monotonic() - t0 < 5 and peak_rss_mib() - rss < 100


def test_lying_zip_bomb_inside_an_ssp_is_caught_while_inflating(tmp_path, good):
    data, crc = deflated_zeros(1024)      # declares 1 MiB, inflates to 1 GiB
    p = ssp_with(tmp_path / "liar.ssp", good, replace={
        "resources/SeriesMount.fmu": member("resources/SeriesMount.fmu", data=data,
                                            declared=MiB, crc=crc)})
    t0 = time.monotonic()
    msg = refused(read_ssp, p, r"inflates to more than the 1.0 MiB its header declares; "
                               r"refusing to extract this SSP file")
    assert "resources/SeriesMount.fmu" in msg
    assert time.monotonic() - t0 < 5


def test_total_size_limit_is_configurable(tmp_path, good, monkeypatch):
    size = sum(len(c) for _, c in good[1])
    monkeypatch.setenv("MOUNTFMI_FMU_MAX_BYTES", str(size - 1))
    refused(read_ssp, good[0], r"qc.ssp is .* uncompressed, more than the limit")
    monkeypatch.setenv("MOUNTFMI_FMU_MAX_BYTES", str(size))
    assert len(read_ssp(good[0]).components) == 3


def test_too_many_entries(tmp_path, good, monkeypatch):
    monkeypatch.setenv("MOUNTFMI_FMU_MAX_ENTRIES", "5")
    p = ssp_with(tmp_path / "many.ssp", good,
                 extra=[member(f"resources/x{i}.txt", b"x") for i in range(10)])
    refused(read_ssp, p, r"many.ssp has \d+ entries, more than the limit of 5 "
                         r"\(MOUNTFMI_FMU_MAX_ENTRIES\)")


# ------------------------------------------------------------------ huge SystemStructure.ssd

def test_huge_system_structure_is_refused_before_it_is_read(tmp_path, good):
    data, crc = deflated_zeros(300)
    p = ssp_with(tmp_path / "huge.ssp", good, replace={
        "SystemStructure.ssd": member("SystemStructure.ssd", data=data, declared=300 * MiB,
                                      crc=crc)})
    rss, t0 = peak_rss_mib(), time.monotonic()
    for call in (read_ssp, parameter_set, validate_ssd):
        refused(call, p, r"huge.ssp: SystemStructure.ssd is 300.0 MiB, more than the limit "
                         r"of 64.0 MiB \(MOUNTFMI_FMU_MAX_MD_BYTES\)")
    assert time.monotonic() - t0 < 5 and peak_rss_mib() - rss < 100


def test_huge_system_structure_that_lies_is_caught_while_inflating(tmp_path, good):
    data, crc = deflated_zeros(300)
    p = ssp_with(tmp_path / "huge-liar.ssp", good, replace={
        "SystemStructure.ssd": member("SystemStructure.ssd", data=data, declared=20000,
                                      crc=crc)})
    rss = peak_rss_mib()
    refused(read_ssp, p, r"SystemStructure.ssd' inflates to more than the 20000 bytes its "
                         r"header declares")
    assert peak_rss_mib() - rss < 100


def test_system_structure_limit_is_configurable(tmp_path, good, monkeypatch):
    monkeypatch.setenv("MOUNTFMI_FMU_MAX_MD_BYTES", str(len(ssd_of(good)) - 1))
    refused(read_ssp, good[0], r"SystemStructure.ssd is .* more than the limit")
    monkeypatch.setenv("MOUNTFMI_FMU_MAX_MD_BYTES", str(len(ssd_of(good))))
    ps = {p.name: float(p.value) for p in parameter_set(good[0]).parameters}
    assert ps["body.M"] == 300.0            # (the FMUs' own modelDescriptions are larger)


# ------------------------------------------------------------------ names

@pytest.mark.parametrize("name,why", [
    ("../evil.fmu", "contains '..' and would escape"),
    ("resources/../../evil.fmu", "contains '..' and would escape"),
    ("/tmp/evil.fmu", "is an absolute path"),
    ("C:/evil.fmu", "has a drive letter"),
    ("resources/" + "x" * 300 + ".fmu", "longer than 255 bytes"),
])
def test_bad_entry_names_are_refused(tmp_path, good, name, why):
    p = ssp_with(tmp_path / "names.ssp", good, extra=[member(name, b"x")])
    refused(read_ssp, p, why)


def test_component_source_with_dotdot_is_refused(tmp_path, good):
    ssd = ssd_of(good).replace(b'source="resources/Body.fmu"',
                               b'source="resources/../../Body.fmu"')
    p = ssp_with(tmp_path / "src.ssp", good,
                 replace={"SystemStructure.ssd": member("SystemStructure.ssd", ssd)})
    refused(read_ssp, p, r"src.ssp: component 'body' refers to 'resources/../../Body.fmu' "
                         r"contains '..'")


def test_names_are_normalised_before_the_checks(tmp_path, good):
    # './SystemStructure.ssd' beside the checked 'SystemStructure.ssd' would replace it
    p = ssp_with(tmp_path / "dup.ssp", good, extra=[member("./SystemStructure.ssd", b"<x/>")])
    refused(read_ssp, p, r"archive entries 'SystemStructure.ssd' and './SystemStructure.ssd' "
                         r"are the same file")
    p = ssp_with(tmp_path / "dup2.ssp", good,
                 extra=[member("resources//./Body.fmu", b"not an fmu")])
    refused(read_ssp, p, r"are the same file 'resources/Body.fmu' once normalised")
    # alone, a './' name is the entry it names
    p = ssp_with(tmp_path / "dot.ssp", good, rename={"SystemStructure.ssd":
                                                     "./SystemStructure.ssd",
                                                     "resources/Body.fmu":
                                                     "resources/./Body.fmu"})
    a = read_ssp(p)
    assert sorted(Path(c.fmu).name for c in a.components) == [
        "BaseExcitation.fmu", "Body.fmu", "SeriesMount.fmu"]


def test_links_other_compression_and_missing_parts(tmp_path, good):
    p = ssp_with(tmp_path / "link.ssp", good,
                 extra=[member("resources/l.fmu", b"/etc/passwd", mode=0o120777)])
    refused(read_ssp, p, "is a symbolic link")
    p = ssp_with(tmp_path / "bz.ssp", good, extra=[member("x.bin", b"x", method=12)])
    refused(read_ssp, p, r"uses compression method 12 \(bzip2\)")
    p = raw_zip(tmp_path / "nossd.ssp", [member("resources/Body.fmu", b"x")])
    refused(read_ssp, p, "has no SystemStructure.ssd")
    p = ssp_with(tmp_path / "nofmu.ssp", good, rename={"resources/Body.fmu": "other/Body.fmu"})
    refused(read_ssp, p, r"component 'body' refers to 'resources/Body.fmu' is not in the "
                         r"archive")
    p = tmp_path / "text.ssp"
    p.write_text("not a zip")
    refused(read_ssp, p, "text.ssp is not an SSP file")
    refused(read_ssp, tmp_path / "missing.ssp", "SSP file not found")
    p = ssp_with(tmp_path / "badxml.ssp", good, replace={
        "SystemStructure.ssd": member("SystemStructure.ssd", b"<ssd:System")})
    refused(read_ssp, p, "badxml.ssp: SystemStructure.ssd is not well-formed XML")


def test_entities_are_not_expanded(tmp_path, good):
    laughs = (b'<?xml version="1.0"?><!DOCTYPE l [<!ENTITY a "aaaaaaaaaa">'
              + b"".join(b'<!ENTITY %c "%s">' % (ord("b") + i, (b"&%c;" % (ord("a") + i)) * 10)
                         for i in range(8))
              + b']><l>&i;</l>')
    p = ssp_with(tmp_path / "laughs.ssp", good,
                 replace={"SystemStructure.ssd": member("SystemStructure.ssd", laughs)})
    rss = peak_rss_mib()
    with pytest.raises(AssemblyError):
        read_ssp(p)
    assert peak_rss_mib() - rss < 100


# ------------------------------------------------------------------ where the FMUs go

def test_fmus_go_into_the_process_extraction_folder_removed_at_exit(tmp_path, good):
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    code = ("import sys, tempfile\nfrom pathlib import Path\n"
            "from mountfmi import fmu\nfrom mountfmi.cosim.ssp import read_ssp\n"
            "a = read_ssp(sys.argv[1])\n"
            "root = Path(tempfile.gettempdir()).resolve()\n"
            "for c in a.components:\n"
            "    assert fmu._root in Path(c.fmu).parents, c.fmu\n"
            "    assert Path(c.fmu).is_file()\n"
            "print(sorted(p.name for p in root.iterdir()))\n")
    env = dict(os.environ, TMPDIR=str(tmp), PYTHONPATH=str(REPO / "python"))
    r = subprocess.run([sys.executable, "-c", code, str(good[0])], env=env,
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    during = eval(r.stdout.strip().splitlines()[-1])
    assert [n for n in during if n.startswith("mountfmi-fmus-")], during
    assert not [n for n in during if n.startswith("mountfmi-ssp-")], during
    assert not [p.name for p in tmp.iterdir() if p.name.startswith("mountfmi-f")], \
        "the extraction folder outlived its process"
