"""Bounded, normalised FMU loading and extraction folders that do not outlive their process
(issue #16, items 4 and the zip cases of 5).

Every hostile or damaged archive is refused with an FMUError naming the FMU (and the entry
at fault) -- from the central directory before anything is extracted where the archive
says what it is, while extracting where it lies.  Every process removes its
$TMPDIR/mountfmi-fmus-* folder, pool and Dask workers included, and a killed process's
folder is reclaimed by the next one.
"""
import hashlib
import json
import os
import random
import signal
import struct
import subprocess
import sys
import time
import zipfile
import zlib
from pathlib import Path

import pytest

from mountfmi import fmu, sweep
from mountfmi.sweep import cluster

REPO = Path(__file__).resolve().parents[1]
FMUS = REPO / "fmus"
GOOD = FMUS / "Body.fmu"
MiB = 2**20


# ------------------------------------------------------------------ writing archives by hand

def good_members(src=GOOD):
    """(name, content) of every entry of a shipped FMU."""
    with zipfile.ZipFile(src) as z:
        return [(i.filename, z.read(i)) for i in z.infolist()]


def member(name, content=b"", *, method=8, flags=0, declared=None, crc=None, data=None,
           local_flags=None, mode=0o100644):
    """One entry for raw_zip: `content` compressed with `method` unless `data` (the bytes
    as stored) is given; `declared` and `crc` override the header fields (lies)."""
    if data is None:
        if method == 8:
            c = zlib.compressobj(6, zlib.DEFLATED, -15)
            data = c.compress(content) + c.flush()
        else:
            data = content
    return {"name": name.encode() if isinstance(name, str) else name, "data": data,
            "method": method, "flags": flags,
            "local_flags": flags if local_flags is None else local_flags,
            "size": len(content) if declared is None else declared,
            "crc": zlib.crc32(content) if crc is None else crc, "mode": mode}


def raw_zip(path, members, total_override=None):
    """A zip written field by field (no zip64), so headers can say what they like."""
    out, central = bytearray(), bytearray()
    for m in members:
        offset = len(out)
        out += struct.pack("<4sHHHHHIIIHH", b"PK\x03\x04", 20, m["local_flags"], m["method"],
                           0, 0x21, m["crc"], len(m["data"]), m["size"], len(m["name"]), 0)
        out += m["name"] + m["data"]
        central += struct.pack("<4sHHHHHHIIIHHHHHII", b"PK\x01\x02", 0x031E, 20, m["flags"],
                               m["method"], 0, 0x21, m["crc"], len(m["data"]), m["size"],
                               len(m["name"]), 0, 0, 0, 0, m["mode"] << 16, offset)
        central += m["name"]
    n = len(members) if total_override is None else total_override
    eocd = struct.pack("<4sHHHHIIH", b"PK\x05\x06", 0, 0, n, n, len(central), len(out), 0)
    Path(path).write_bytes(bytes(out + central + eocd))
    return Path(path)


def fmu_with(path, extra=(), drop=(), src=GOOD, **kw):
    """A copy of a shipped FMU (entries as raw_zip members) plus `extra` members."""
    ms = [member(n, c) for n, c in good_members(src) if n not in drop]
    return raw_zip(path, ms + list(extra), **kw)


def deflated_zeros(n_mib):
    """A raw deflate stream of n_mib MiB of zeros, built in milliseconds: one full-flushed
    (byte-aligned, self-contained) block of 1 MiB repeated, then an empty final block."""
    c = zlib.compressobj(9, zlib.DEFLATED, -15)
    block = c.compress(bytes(MiB)) + c.flush(zlib.Z_FULL_FLUSH)
    crc, zeros = 0, bytes(MiB)
    for _ in range(n_mib):
        crc = zlib.crc32(zeros, crc)
    return block * n_mib + zlib.compressobj(9, zlib.DEFLATED, -15).flush(), crc


def extracted_dirs():
    """The FMU folders extracted so far by this process."""
    root = fmu._root
    if root is None or not root.is_dir():
        return set()
    return {p.name for p in root.iterdir() if p.is_dir()}


def refused(path, match, **kw):
    before = extracted_dirs()
    with pytest.raises(fmu.FMUError, match=match) as err:
        fmu.open_fmu(path, **kw)
    msg = str(err.value)
    assert Path(path).name in msg and "\n" not in msg
    assert extracted_dirs() == before, "a refused FMU left files behind"
    return msg


@pytest.fixture
def no_extraction(monkeypatch):
    """Fails the test if anything is extracted (or the folder for it created)."""
    def boom(*a, **k):
        raise AssertionError("extraction started")
    monkeypatch.setattr(fmu, "_extraction_root", boom)
    monkeypatch.setattr(fmu, "_extract", boom)


# ------------------------------------------------------------------ sizes: zip bombs

def test_defaults_are_generous_for_every_shipped_fmu():
    lim = fmu.Limits.current()
    assert (lim.max_bytes, lim.max_entries, lim.max_md_bytes, lim.max_name) == (
        512 * MiB, 10_000, 64 * MiB, 1024)
    for p in sorted(FMUS.glob("**/*.fmu")):
        with zipfile.ZipFile(p) as z:
            infos = z.infolist()
        assert len(infos) * 100 < lim.max_entries
        assert sum(i.file_size for i in infos) * 100 < lim.max_bytes
        assert max(len(i.filename) for i in infos) * 10 < lim.max_name


def test_zip_bomb_is_refused_from_the_central_directory(tmp_path, no_extraction):
    # repro: a 1.1 MB FMU that extracted 1 GiB of zeros and ran
    data, crc = deflated_zeros(1024)
    p = fmu_with(tmp_path / "bomb.fmu", [member("resources/zeros.bin", data=data,
                                                declared=1024 * MiB, crc=crc)])
    assert p.stat().st_size < 2 * MiB
    t0 = time.monotonic()
    msg = refused(p, r"resources/zeros.bin.*1024.0 MiB uncompressed, more than the limit "
                     r"of 512.0 MiB \(MOUNTFMI_FMU_MAX_BYTES\)")
    assert time.monotonic() - t0 < 1.0, msg


def test_many_entries_summing_over_the_limit(tmp_path, no_extraction, monkeypatch):
    monkeypatch.setenv("MOUNTFMI_FMU_MAX_BYTES", "4M")
    data, crc = deflated_zeros(1)
    extra = [member(f"resources/z{i}.bin", data=data, declared=MiB, crc=crc) for i in range(5)]
    refused(fmu_with(tmp_path / "sum.fmu", extra), r"sum.fmu is 5\.\d MiB uncompressed, "
            r"more than the limit of 4.0 MiB")


def test_total_size_limit_is_configurable(tmp_path, monkeypatch):
    size = sum(len(c) for _, c in good_members())           # Body.fmu: ~0.85 MB
    monkeypatch.setenv("MOUNTFMI_FMU_MAX_BYTES", str(size - 1))
    p = fmu_with(tmp_path / "a.fmu")
    refused(p, "more than the limit")
    monkeypatch.setenv("MOUNTFMI_FMU_MAX_BYTES", str(size))
    assert fmu.open_fmu(p).md.modelName


@pytest.mark.parametrize("crc_of", ["whole stream", "declared prefix"])
def test_lying_header_gets_no_further_than_its_lie(tmp_path, crc_of):
    # the central directory and local header say 4 KiB; the stream inflates to 64 MiB
    data, crc = deflated_zeros(64)
    if crc_of == "declared prefix":
        crc = zlib.crc32(bytes(4096))
    p = fmu_with(tmp_path / "liar.fmu", [member("resources/liar.bin", data=data,
                                                declared=4096, crc=crc)])
    refused(p, r"'resources/liar.bin' inflates to more than the 4096 bytes its header "
               "declares")


def test_header_claiming_more_than_the_stream_holds(tmp_path):
    p = fmu_with(tmp_path / "short.fmu", [member("resources/x.bin", b"x" * 100, declared=5000)])
    refused(p, r"damaged zip archive: entry 'resources/x.bin' holds 100 bytes, not the 5000")


def test_bad_crc(tmp_path):
    p = fmu_with(tmp_path / "crc.fmu", [member("resources/x.bin", b"x" * 100, crc=1234)])
    refused(p, "bad CRC-32")


def test_entry_count_limit_is_checked_before_zipfile_parses(tmp_path, monkeypatch,
                                                           no_extraction):
    monkeypatch.setenv("MOUNTFMI_FMU_MAX_ENTRIES", "10")
    n = len(good_members())
    refused(fmu_with(tmp_path / "n.fmu"), rf"n.fmu has {n} entries, more than the limit of 10")
    # an end record that understates the count: the records themselves are counted
    understated = fmu_with(tmp_path / "m.fmu", total_override=5)
    parsed = []
    monkeypatch.setattr(zipfile.ZipFile, "_RealGetContents", lambda self: parsed.append(1))
    refused(understated, r"m.fmu has more than 10 entries")
    assert not parsed


# ------------------------------------------------------------------ the modelDescription

def padded_md_member(n_mib):
    """modelDescription.xml with an n_mib MiB comment, deflated in milliseconds (segments
    compressed apart, each ending byte-aligned, as in deflated_zeros)."""
    md = dict(good_members())["modelDescription.xml"]
    head, sep, rest = md.partition(b"?>")
    head, tail, spaces = head + sep + b"\n<!--", b"-->" + rest, b" " * MiB

    def seg(data, final=False):
        c = zlib.compressobj(9, zlib.DEFLATED, -15)
        return c.compress(data) + c.flush(zlib.Z_FINISH if final else zlib.Z_FULL_FLUSH)
    crc = zlib.crc32(head)
    for _ in range(n_mib):
        crc = zlib.crc32(spaces, crc)
    crc = zlib.crc32(tail, crc)
    data = seg(head) + seg(spaces) * n_mib + seg(tail, final=True)
    return member("modelDescription.xml", data=data, crc=crc,
                  declared=len(head) + n_mib * MiB + len(tail))


def test_huge_model_description_is_refused_before_it_is_read(tmp_path, monkeypatch,
                                                             no_extraction):
    # repro: a 300 MB modelDescription took 630 MB of memory before it was refused
    monkeypatch.setattr(fmu.fmpy, "read_model_description",
                        lambda *a, **k: pytest.fail("modelDescription parsed"))
    p = fmu_with(tmp_path / "md.fmu", [padded_md_member(300)], drop={"modelDescription.xml"})
    assert p.stat().st_size < 2 * MiB
    refused(p, r"md.fmu: modelDescription.xml is 300.0 MiB, more than the limit of "
               r"64.0 MiB \(MOUNTFMI_FMU_MAX_MD_BYTES\)")


def test_model_description_limit_is_configurable(tmp_path, monkeypatch):
    p = fmu_with(tmp_path / "md.fmu", [padded_md_member(2)], drop={"modelDescription.xml"})
    assert fmu.open_fmu(p).identifier_cs == "Body"      # 2 MiB: fine by default
    monkeypatch.setenv("MOUNTFMI_FMU_MAX_MD_BYTES", "1M")
    refused(fmu_with(tmp_path / "md2.fmu", [padded_md_member(2)], drop={"modelDescription.xml"}),
            "more than the limit of 1.0 MiB")


@pytest.mark.parametrize("value", ["lots", "-5", "0", "1.5G"])
def test_bad_limit_setting_is_one_line_naming_the_variable(tmp_path, monkeypatch, value):
    monkeypatch.setenv("MOUNTFMI_FMU_MAX_BYTES", value)
    with pytest.raises(fmu.FMUError, match=r"MOUNTFMI_FMU_MAX_BYTES=.* is not a positive "
                                           r"whole number.*default is 536870912"):
        fmu.open_fmu(GOOD)


@pytest.mark.parametrize("value, expected", [("4096", 4096), ("64K", 65536), ("2M", 2 * MiB),
                                             ("1G", 2**30), ("3 MiB", 3 * MiB)])
def test_limit_setting_units(monkeypatch, value, expected):
    monkeypatch.setenv("MOUNTFMI_FMU_MAX_MD_BYTES", value)
    assert fmu.Limits.current().max_md_bytes == expected


# ------------------------------------------------------------------ names

EVIL_MD = b"<?xml version='1.0'?><fmiModelDescription/>"
EVIL_SO = b"\x7fELF not the validated binary"


@pytest.mark.parametrize("name, content", [
    ("./modelDescription.xml", EVIL_MD),             # repro: replaced the validated one
    ("binaries/linux64/./Body.so", EVIL_SO),         # repro: replaced the checked binary
    ("binaries//linux64/Body.so", EVIL_SO),
    ("./binaries/linux64/Body.so", EVIL_SO),
    ("binaries\\linux64\\Body.so", EVIL_SO),
    ("binaries/linux64/Body.so", EVIL_SO),           # a plain duplicate
])
def test_names_are_normalised_and_duplicates_refused(tmp_path, name, content, no_extraction):
    p = fmu_with(tmp_path / "dup.fmu", [member(name, content)])
    refused(p, r"dup.fmu: archive entries '.*' and '.*' are the same file '(modelDescription"
               r".xml|binaries/linux64/Body.so)' once normalised")


def test_normalised_names_are_what_is_extracted(tmp_path):
    ren = {"modelDescription.xml": "./modelDescription.xml",
           "binaries/linux64/Body.so": "binaries/linux64/./Body.so",
           "documentation/index.html": "documentation\\index.html"}
    ms = [member(ren.get(n, n), c) for n, c in good_members()]
    p = raw_zip(tmp_path / "dots.fmu", ms + [member("./", b""), member("resources/", b"")])
    loaded = fmu.open_fmu(p)
    d = Path(loaded.unzipdir)
    assert (d / "modelDescription.xml").is_file()
    assert (d / "binaries/linux64/Body.so").read_bytes() == dict(good_members())[
        "binaries/linux64/Body.so"]
    assert (d / "documentation/index.html").is_file() and (d / "resources").is_dir()
    assert not [q for q in d.rglob("*") if "\\" in q.name or q.name == "."]
    inst = fmu.instantiate(loaded, "cs")       # the binary checked is the binary loaded
    inst.freeInstance()


@pytest.mark.parametrize("name, match", [
    ("resources/" + "a" * 300, "has a file or folder name longer than 255 bytes"),  # repro
    ("resources/" + "é" * 130, "longer than 255 bytes"),        # 260 bytes in UTF-8
    ("/".join(["resources"] + ["abcdefgh"] * 120), r"is 1089 characters long, more than the "
                                                     r"limit of 1024 \(MOUNTFMI_FMU_MAX_NAME\)"),
    ("C:/evil.txt", "drive letter"),
    ("C:evil.txt", "drive letter"),
    ("resources/a:b", "drive letter or ':'"),
    ("\\evil.txt", "absolute path and would escape the extraction folder"),
    ("resources/../../evil.txt", "contains '..' and would escape"),
    ("resources\\..\\..\\evil.txt", "contains '..' and would escape"),
    ("resources/x\0.so", "NUL character"),
])
def test_bad_names(tmp_path, name, match, no_extraction):
    p = fmu_with(tmp_path / "names.fmu", [member(name, b"x")])
    msg = refused(p, match)
    assert "names.fmu: archive entry" in msg


def test_name_length_limit_is_configurable(tmp_path, monkeypatch):
    p = fmu_with(tmp_path / "n.fmu", [member("resources/" + "a" * 50, b"x")])
    assert fmu.open_fmu(p)
    monkeypatch.setenv("MOUNTFMI_FMU_MAX_NAME", "40")
    refused(fmu_with(tmp_path / "n2.fmu", [member("resources/" + "a" * 50, b"x")]),
            "60 characters long, more than the limit of 40")


def test_file_that_is_also_a_folder(tmp_path, no_extraction):
    p = fmu_with(tmp_path / "ff.fmu", [member("resources", b"x"), member("resources/y", b"y")])
    refused(p, r"'resources' is a file and also the folder of 'resources/y'")


@pytest.mark.parametrize("mode, match", [(0o120777, "symbolic link"), (0o010644, "pipe"),
                                         (0o020644, "device")])
def test_links_and_special_files(tmp_path, mode, match, no_extraction):
    p = fmu_with(tmp_path / "l.fmu", [member("resources/link", b"/etc/passwd", mode=mode)])
    refused(p, match)


# ------------------------------------------------------------------ methods, encryption, damage

@pytest.mark.parametrize("method, label", [(zipfile.ZIP_BZIP2, "bzip2"),
                                           (zipfile.ZIP_LZMA, "lzma")])
def test_compression_methods_python_reads_are_still_refused(tmp_path, method, label,
                                                            no_extraction):
    # supported: stored and deflate only, the methods FMUs use and every importer reads
    p = tmp_path / "m.fmu"
    with zipfile.ZipFile(p, "w", zipfile.ZIP_DEFLATED) as z:
        for n, c in good_members():
            z.writestr(n, c)
        z.writestr("resources/table.txt", b"1 2 3\n" * 100, compress_type=method)
    refused(p, rf"m.fmu: archive entry 'resources/table.txt' uses compression method "
               rf"{method} \({label}\); FMUs may use only stored \(0\) or deflate \(8\)")


@pytest.mark.parametrize("method, label", [(9, "deflate64"), (98, "ppmd"), (93, "zstd"),
                                           (77, "unknown")])
def test_compression_methods_python_cannot_read(tmp_path, method, label, no_extraction):
    # repro: a raw NotImplementedError without the FMU's name
    p = fmu_with(tmp_path / "m.fmu", [member("resources/x.bin", b"x", method=method,
                                             data=b"x")])
    refused(p, rf"method {method} \({label}\)")


def test_stored_entries_are_fine(tmp_path):
    ms = [member(n, c, method=0) for n, c in good_members()]
    assert fmu.open_fmu(raw_zip(tmp_path / "stored.fmu", ms)).identifier_cs == "Body"


@pytest.mark.parametrize("flags, local_flags", [(0x1, 0x1), (0x41, 0x41), (0x0, 0x1)])
def test_encrypted_entries(tmp_path, flags, local_flags):
    # repro: a raw RuntimeError "password required" without the FMU's name (the last case:
    # only the local header says so)
    p = fmu_with(tmp_path / "enc.fmu", [member("resources/secret.bin", b"s" * 64,
                                               flags=flags, local_flags=local_flags)])
    refused(p, r"enc.fmu: archive entry 'resources/secret.bin' is encrypted")


def test_aes_encrypted_entry(tmp_path, no_extraction):
    p = fmu_with(tmp_path / "aes.fmu", [member("resources/s.bin", b"s", method=99, data=b"s",
                                               flags=0x1)])
    refused(p, "is encrypted")


def test_truncated_archives(tmp_path):
    whole = GOOD.read_bytes()
    for frac in (0.0, 0.01, 0.3, 0.5, 0.9, 0.99, 0.9999):
        p = tmp_path / f"cut{frac}.fmu"
        p.write_bytes(whole[:int(len(whole) * frac)])
        refused(p, r"not an FMU \(not a zip archive, or a truncated one")
    # cut inside the data, the central directory kept: the entry cut short is named
    with zipfile.ZipFile(GOOD) as z:
        so = z.getinfo("binaries/linux64/Body.so")
        cd_start = min(i.header_offset for i in z.infolist() if i.header_offset > so.header_offset)
    cut = tmp_path / "hole.fmu"
    tail = whole[cd_start:]
    data = whole[:so.header_offset + 100]
    # keep the directory's offsets right: pad the hole with zeros (the bytes are gone, not shifted)
    cut.write_bytes(data + bytes(cd_start - len(data)) + tail)
    refused(cut, r"hole.fmu is a damaged zip archive: entry 'binaries/linux64/Body.so' "
                 "(does not inflate|has a bad CRC|ends before)")


def test_corrupt_central_directory_is_always_an_fmu_error(tmp_path):
    # repro: BadZipFile/OSError/struct.error/UnicodeDecodeError... from bit flips
    whole = bytearray(GOOD.read_bytes())
    with zipfile.ZipFile(GOOD) as z:
        cd = max(i.header_offset for i in z.infolist())
        cd += len(z.infolist()[-1].filename) + 30 + z.infolist()[-1].compress_size
    rng = random.Random(16)
    outcomes = {"refused": 0, "opened": 0}
    for k in range(120):
        b = bytearray(whole)
        for _ in range(rng.choice([1, 2, 4])):
            i = rng.randrange(cd, len(b))
            b[i] ^= 1 << rng.randrange(8)
        p = tmp_path / f"flip{k}.fmu"
        p.write_bytes(bytes(b))
        try:
            fmu.open_fmu(p)
            outcomes["opened"] += 1
        except fmu.FMUError as exc:
            assert p.name in str(exc) and "\n" not in str(exc)
            outcomes["refused"] += 1
    assert outcomes["refused"] > 30, outcomes


def test_end_record_pointing_outside_the_file(tmp_path):
    b = bytearray(GOOD.read_bytes())
    struct.pack_into("<I", b, len(b) - 6, 0x7FFFFFF0)   # central directory offset
    p = tmp_path / "far.fmu"
    p.write_bytes(bytes(b))
    refused(p, "far.fmu")


def test_unreadable_fmu(tmp_path):
    if os.geteuid() == 0:
        pytest.skip("root reads every file")
    p = fmu_with(tmp_path / "locked.fmu")
    p.chmod(0)
    refused(p, "locked.fmu: cannot read it")


# ------------------------------------------------------------------ extraction folders

ENV = dict(os.environ, PYTHONPATH=str(REPO / "python"))


def _env(tmpdir, **extra):
    env = dict(ENV, TMPDIR=str(tmpdir), **extra)
    env.pop("MOUNTFMI_FMU_MAX_BYTES", None)
    return env


def folders(tmpdir, prefix="mountfmi-fmus-"):
    return sorted(p.name for p in Path(tmpdir).iterdir() if p.name.startswith(prefix))


HOLD = ("import sys, time\nfrom mountfmi import fmu\n"
        "l = fmu.open_fmu(sys.argv[1])\nprint(l.unzipdir, flush=True)\ntime.sleep(120)\n")


def test_a_process_removes_its_folder_when_it_ends(tmp_path):
    r = subprocess.run([sys.executable, "-c", "from mountfmi import fmu; import sys; "
                        "print(fmu.open_fmu(sys.argv[1]).unzipdir)", str(GOOD)],
                       env=_env(tmp_path), capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith(str(tmp_path))
    assert folders(tmp_path) == []


def test_a_sigkilled_processs_folder_is_reclaimed_by_the_next(tmp_path):
    # repro: 48 folders after 15 killed runs
    for _ in range(3):
        p = subprocess.Popen([sys.executable, "-c", HOLD, str(GOOD)], env=_env(tmp_path),
                             stdout=subprocess.PIPE, text=True)
        killed = Path(p.stdout.readline().strip()).parent.name
        assert folders(tmp_path) == [killed]     # its killed predecessor's folder is gone
        p.send_signal(signal.SIGKILL)
        p.wait()
        p.stdout.close()
        assert folders(tmp_path) == [killed]     # killed: the folder stays, for now
    live = subprocess.Popen([sys.executable, "-c", HOLD, str(GOOD)], env=_env(tmp_path),
                            stdout=subprocess.PIPE, text=True)
    try:
        mine = Path(live.stdout.readline().strip()).parent.name
        assert folders(tmp_path) == [mine]                 # the last killed one is gone
        # a process that is alive keeps its folder when another one starts
        r = subprocess.run([sys.executable, "-c", "from mountfmi import fmu; import sys; "
                            "fmu.open_fmu(sys.argv[1])", str(GOOD)], env=_env(tmp_path),
                           capture_output=True, text=True, timeout=60)
        assert r.returncode == 0, r.stderr
        assert folders(tmp_path) == [mine]
    finally:
        live.kill()
        live.wait()
        live.stdout.close()


def test_reclaim_leaves_what_is_not_ours_to_remove(tmp_path):
    old = time.time() - 2 * fmu.STALE_UNLOCKED_AGE
    legacy = tmp_path / "mountfmi-fmus-legacy1"      # an older version's folder: no lock file
    (legacy / "Body-x").mkdir(parents=True, mode=0o700)
    legacy.chmod(0o700)
    os.utime(legacy, (old, old))
    young = tmp_path / "mountfmi-fmus-young123"      # no lock file yet: being created
    young.mkdir(mode=0o700)
    shared = tmp_path / "mountfmi-fmus-shared12"     # writable by others: never touched
    shared.mkdir()
    shared.chmod(0o777)
    os.utime(shared, (old, old))
    other = tmp_path / "mountfmi-fmus-elsewhere"     # a live process on another host
    other.mkdir(mode=0o700)
    (other / ".owner").write_text("1 some-other-host\n")
    link = tmp_path / "mountfmi-fmus-link1234"       # a link to a folder: never followed
    target = tmp_path / "target"
    target.mkdir(mode=0o700)
    (target / "keep").write_text("x")
    link.symlink_to(target)
    half = tmp_path / "mountfmi-dask-fmus-0123456789abcdef.abc123"   # a Dask worker's half
    half.mkdir(mode=0o700)
    os.utime(half, (old, old))
    removed = fmu.reclaim_stale_extractions(tmp_path)
    assert sorted(p.name for p in removed) == [half.name, legacy.name]
    assert young.is_dir() and shared.is_dir() and other.is_dir() and (target / "keep").exists()
    if os.geteuid() == 0:       # another user's stale-looking folder
        foreign = tmp_path / "mountfmi-fmus-foreign1"
        foreign.mkdir(mode=0o700)
        os.utime(foreign, (old, old))
        os.chown(foreign, 65534, 65534)
        assert fmu.reclaim_stale_extractions(tmp_path) == []
        assert foreign.is_dir()


@pytest.mark.parametrize("start", ["fork", "spawn"])
def test_pool_workers_leave_no_folder_behind(tmp_path, start):
    # repro: 2 mountfmi-fmus-* folders (~0.9 MB each) left after every --jobs 2 sweep
    tmpdir = tmp_path / "tmp"
    tmpdir.mkdir()
    assert folders(tmpdir) == []
    p = subprocess.Popen([sys.executable, "-m", "mountfmi", "sweep", "--mount", "series",
                          "--vary", "C=400,700", "--freq", "0.5:5:5:log", "--no-plots",
                          "--method", "linearize", "--jobs", "2", "--out", str(tmp_path / "out")],
                         env=_env(tmpdir, MOUNTFMI_MP_START=start), cwd=REPO,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    _, err = p.communicate(timeout=300)
    assert p.returncode == 0, err
    workers = {json.loads(q.read_text())["worker"]
               for q in (tmp_path / "out" / "journal").glob("*.json")}
    assert workers and all(int(w.rsplit(":", 1)[1]) != p.pid for w in workers)  # pool workers
    assert folders(tmpdir) == []
    assert list(tmpdir.iterdir()) == []


def test_pool_worker_whose_parent_was_killed_removes_its_folder(tmp_path):
    tmpdir = tmp_path / "tmp"
    tmpdir.mkdir()
    p = subprocess.Popen([sys.executable, "-m", "mountfmi", "sweep", "--mount", "series",
                          "--vary", "C=400,700,1000,1400", "--method", "multisine",
                          "--freq", "0.1:100:200:log", "--no-plots", "--jobs", "2",
                          "--out", str(tmp_path / "out")], env=_env(tmpdir), cwd=REPO,
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    t_end = time.monotonic() + 60
    while time.monotonic() < t_end and len(folders(tmpdir)) < 2 and p.poll() is None:
        time.sleep(0.05)
    assert len(folders(tmpdir)) == 2, "the workers did not start"
    p.send_signal(signal.SIGKILL)     # the parent only: its workers notice and leave
    p.wait()
    t_end = time.monotonic() + 30
    while time.monotonic() < t_end and folders(tmpdir):
        time.sleep(0.1)
    assert folders(tmpdir) == []


# ------------------------------------------------------------------ Dask workers' FMU folders

def _bundle(names=("Body.fmu", "fmi3/Body.fmu")):
    return cluster._fmu_bundle(FMUS, names)


@pytest.fixture
def private_tmp(tmp_path, monkeypatch):
    d = tmp_path / "tmp"
    d.mkdir(mode=0o700)
    monkeypatch.setattr("tempfile.tempdir", str(d))
    monkeypatch.setattr(cluster, "_fmu_dirs", {})
    return d


def test_dask_folder_is_written_once_and_reused(private_tmp):
    digest, blobs = _bundle()
    d = Path(cluster._materialize_fmus(digest, blobs))
    assert d == private_tmp / f"mountfmi-dask-fmus-{digest[:16]}"
    assert (d / "fmi3" / "Body.fmu").read_bytes() == blobs["fmi3/Body.fmu"]
    cluster._fmu_dirs.clear()                      # a new worker process
    mtime = (d / "Body.fmu").stat().st_mtime_ns
    assert Path(cluster._materialize_fmus(digest, blobs)) == d
    assert (d / "Body.fmu").stat().st_mtime_ns == mtime


def _plant(private_tmp, digest, blobs, how):
    """A folder where the worker's FMUs go, made wrong in the way `how` says."""
    d = private_tmp / f"mountfmi-dask-fmus-{digest[:16]}"
    d.mkdir(mode=0o700)
    for n, b in blobs.items():
        (d / n).parent.mkdir(exist_ok=True, mode=0o700)
        (d / n).write_bytes(b)
    (d / ".complete").write_text(digest)
    if how == "changed FMU":
        (d / "Body.fmu").write_bytes(blobs["Body.fmu"][:-1] + b"\1")
    elif how == "extra file":
        (d / "fmi3" / "evil.so").write_bytes(b"\x7fELF")
    elif how == "subfolder writable by others":
        (d / "fmi3").chmod(0o777)
    elif how == "FMU is a link":
        (d / "Body.fmu").unlink()
        (d / "Body.fmu").symlink_to(FMUS / "Body.fmu")
    elif how == "writable by others":
        d.chmod(0o777)
    elif how == "foreign owner":
        for p in [d, *d.rglob("*")]:
            os.chown(p, 65534, 65534, follow_symlinks=False)
    elif how == "foreign link":
        real = private_tmp / "real"
        d.rename(real)
        d.symlink_to(real)
        os.chown(d, 65534, 65534, follow_symlinks=False)
    else:
        raise AssertionError(how)
    return d


OURS_BUT_WRONG = ["changed FMU", "extra file", "subfolder writable by others", "FMU is a link"]
NOT_OURS = ["writable by others", "foreign owner", "foreign link"]


@pytest.mark.parametrize("how", OURS_BUT_WRONG + NOT_OURS)
def test_dask_folder_planted_or_changed_is_not_used(private_tmp, how, capfd):
    # repro: a folder planted by another user was reused without a check, loaded as code
    if how.startswith("foreign") and os.geteuid() != 0:
        pytest.skip("needs root to make a folder of another user")
    from mountfmi import cache
    digest, blobs = _bundle()
    planted = _plant(private_tmp, digest, blobs, how)
    d = Path(cluster._materialize_fmus(digest, blobs))
    assert cache.tree_manifest(d, ignore=[".complete"]) == {
        n: hashlib.sha256(b).hexdigest() for n, b in blobs.items()}   # exactly, privately
    if how in OURS_BUT_WRONG:
        assert d == planted                     # ours: replaced in place, for the next one
    else:
        assert d != planted and fmu._root in d.parents   # a private copy, removed with us
        assert "not reusing" in capfd.readouterr().err


def test_dask_bundle_must_match_its_digest(private_tmp):
    digest, blobs = _bundle()
    with pytest.raises(sweep.SweepError, match="does not match its digest"):
        cluster._materialize_fmus("0" * 64, blobs)
    bad = {"../Body.fmu": b"x"}
    with pytest.raises(sweep.SweepError, match="bad entry name"):
        cluster._materialize_fmus(cluster._bundle_digest(bad), bad)


def test_dask_workers_leave_no_extraction_folder(tmp_path):
    distributed = pytest.importorskip("distributed")
    worker_tmp = tmp_path / "worker-tmp"
    worker_tmp.mkdir()
    tasks = sweep.SweepSpec(["series"], varied={"C": [400.0, 700.0, 1000.0]},
                            freq="0.5:5:5:log", method="linearize").tasks()
    with distributed.LocalCluster(processes=True, n_workers=2, threads_per_worker=1,
                                  host="127.0.0.1", dashboard_address=None,
                                  env={"TMPDIR": str(worker_tmp)}) as cluster:
        sweep.run_sweep(tasks, tmp_path / "dask", executor="dask",
                        scheduler=cluster.scheduler_address, plots=False, progress=False)
        during = folders(worker_tmp)
    assert during, "the workers extracted nothing?"
    t_end = time.monotonic() + 10
    while time.monotonic() < t_end and folders(worker_tmp):
        time.sleep(0.1)
    assert folders(worker_tmp) == []
    assert len(folders(worker_tmp, "mountfmi-dask-fmus-")) == 1   # kept for the next sweep
