"""The exporter's object cache: a rebuild compiles only what changed, gives the same
bytes, and a damaged entry is compiled again rather than linked."""
import zipfile

import pytest

from mountfmi.export import frontend, package, toolchain


@pytest.fixture()
def counted(tmp_path, monkeypatch):
    """Builds of one small FMU (host binaries) with a fresh object cache in tmp_path,
    counting the compiler runs."""
    try:
        toolchain.host_target() or pytest.skip("this machine is no build platform")
        toolchain.zig()
    except toolchain.ToolchainError as exc:
        pytest.skip(str(exc))
    monkeypatch.setenv("MOUNTFMI_CACHE", str(tmp_path / "cache"))
    monkeypatch.delenv("MOUNTFMI_OBJECT_CACHE", raising=False)
    runs = []
    real = toolchain.compile_object

    def compile_object(*args, **kw):
        runs.append(args[1])
        return real(*args, **kw)
    monkeypatch.setattr(toolchain, "compile_object", compile_object)
    tree = frontend.load_library(package.DEFAULT_LIBRARY)

    def build(out):
        monkeypatch.setattr(package, "_OBJECT_CACHE", {})   # a new process, as it were
        runs.clear()
        package.build_fmu("MountFMI.FMUs.Body", tree, tmp_path / out, platforms="host")
        with zipfile.ZipFile(tmp_path / out / "Body.fmu") as z:
            binary = next(n for n in z.namelist() if n.startswith("binaries/"))
            return z.read(binary), len(runs)
    return build, tmp_path / "cache" / "objects"


def test_a_rebuild_compiles_nothing_and_gives_the_same_bytes(counted):
    build, folder = counted
    first, n_first = build("a")
    assert n_first >= 5                                  # model.c and the runtime
    assert len(list(folder.glob("*.o"))) == n_first
    again, n_again = build("b")
    assert n_again == 0 and again == first


def test_a_damaged_entry_is_compiled_again(counted):
    build, folder = counted
    first, n_first = build("a")
    victim = sorted(folder.glob("*.o"))[0]
    data = bytearray(victim.read_bytes())
    data[len(data) // 2] ^= 0xFF
    victim.write_bytes(bytes(data))
    again, n_again = build("b")
    assert n_again == 1 and again == first                # only that one, then right
    assert victim.read_bytes() != bytes(data)              # and the entry mended


def test_the_cache_can_be_switched_off(counted, monkeypatch):
    build, folder = counted
    monkeypatch.setenv("MOUNTFMI_OBJECT_CACHE", "0")
    _, n_first = build("a")
    _, n_again = build("b")
    assert n_first == n_again >= 5 and not folder.exists()
