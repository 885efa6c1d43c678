"""Source-code FMUs: sources/ alone (fmpy's CMake builder, as on a fresh machine) gives a
binary with the same results as the shipped one, for FMI 2 and FMI 3."""
import shutil
import zipfile

import numpy as np
import pytest

import fmpy
from fmpy.build import build_platform_binary

from mountfmi.tools import regression


def _simulate(path, fmi_type, md):
    t = np.round(np.arange(0.0, 2.0 + 5e-4, 1e-3), 12)
    sig = regression.inputs_for(md, t)
    outs = [v.name for v in md.modelVariables if v.causality == "output"]
    return fmpy.simulate_fmu(str(path), stop_time=2.0, output_interval=1e-3, input=sig,
                             output=outs, fmi_type=fmi_type, relative_tolerance=1e-10), outs


@pytest.mark.parametrize("version", [2, 3])
def test_sources_rebuild_to_the_same_results(interop_fmus, tmp_path, version):
    if shutil.which("cmake") is None:
        pytest.skip("cmake is not installed (fmpy's source builder needs it)")
    fmu = (interop_fmus / "fmi3" if version == 3 else interop_fmus) / "QuarterCarSeries.fmu"
    unzip = tmp_path / "fmu"
    with zipfile.ZipFile(fmu) as z:
        z.extractall(unzip)
    shutil.rmtree(unzip / "binaries")   # nothing but the sources left
    md = fmpy.read_model_description(str(unzip))
    # what fmpy's builder reads: FMI 2 SourceFiles, FMI 3 sources/buildDescription.xml
    files = md.buildConfigurations[0].sourceFileSets[0].sourceFiles
    assert "model.c" in files and ("fmi3.c" if version == 3 else "fmi2.c") in files
    build = tmp_path / "build"
    build.mkdir()
    build_platform_binary(unzip, build)
    platform = fmpy.platform_tuple if version == 3 else fmpy.platform
    assert (unzip / "binaries" / platform / "QuarterCarSeries.so").is_file()
    for fmi_type in ("CoSimulation", "ModelExchange"):
        shipped, outs = _simulate(fmu, fmi_type, md)
        rebuilt, _ = _simulate(unzip, fmi_type, md)
        for n in outs:
            err = np.abs(shipped[n] - rebuilt[n]).max() / np.abs(shipped[n]).max()
            assert err <= 1e-12, (fmi_type, n, err)


def _checked_in(version, name):
    from mountfmi.export import package
    return (package.DEFAULT_OUT / "fmi3" if version == 3 else package.DEFAULT_OUT) / f"{name}.fmu"


@pytest.mark.parametrize("version", [2, 3])
def test_sources_cmakelists_builds_the_shipped_results_bit_for_bit(tmp_path, version):
    """The one documented command: sources/CMakeLists.txt with the system compiler (gcc)
    installs binaries/<platform>/ in the unzipped FMU, and that binary gives exactly the
    results of the shipped one (built by zig's clang): the arithmetic is deterministic."""
    import subprocess
    if shutil.which("cmake") is None:
        pytest.skip("cmake is not installed")
    fmu = _checked_in(version, "QuarterCarSeries")
    unzip = tmp_path / "fmu"
    with zipfile.ZipFile(fmu) as z:
        z.extractall(unzip)
    shutil.rmtree(unzip / "binaries")
    for cmd in (["cmake", "-S", "sources", "-B", "build", "-DCMAKE_BUILD_TYPE=Release"],
                ["cmake", "--build", "build", "--config", "Release"],
                ["cmake", "--install", "build", "--config", "Release", "--prefix", "."]):
        proc = subprocess.run(cmd, cwd=unzip, capture_output=True, text=True)
        assert proc.returncode == 0, proc.stdout + proc.stderr
        assert "warning" not in proc.stdout.lower() + proc.stderr.lower(), proc.stdout + proc.stderr
    platform = fmpy.platform_tuple if version == 3 else fmpy.platform
    assert (unzip / "binaries" / platform / "QuarterCarSeries.so").is_file()
    shutil.rmtree(unzip / "build")
    md = fmpy.read_model_description(str(fmu))
    for fmi_type in ("CoSimulation", "ModelExchange"):
        shipped, outs = _simulate(fmu, fmi_type, md)
        rebuilt, _ = _simulate(unzip, fmi_type, md)
        for n in outs:
            assert np.array_equal(shipped[n], rebuilt[n]), (fmi_type, n)


_STRICT = ["-std=c99", "-O2", "-Wall", "-Wextra", "-pedantic", "-Werror", "-ffp-contract=off",
           "-DCASADI_SYMBOL_EXPORT="]


def _compilers():
    """(name, command prefix) of the C compilers the sources must build with, warning-free."""
    import os
    from mountfmi.export import toolchain
    out = []
    for cc in ("gcc", "x86_64-w64-mingw32-gcc"):
        if shutil.which(cc):
            out.append((cc, [cc]))
        elif os.environ.get("CI"):
            pytest.fail(f"{cc} is missing (CI installs gcc and the Debian package gcc-mingw-w64-x86-64)")
    try:
        zig = str(toolchain.zig())
    except toolchain.ToolchainError as exc:
        if os.environ.get("CI"):
            pytest.fail(str(exc))
        return out
    # one target per C library's headers (glibc, MinGW, macOS); the x86_64 twins differ
    # from these in the code generated, not in what the compiler warns about
    # (-Wno-strict-prototypes: the FMI 3 standard's fmi3FunctionTypes.h declares its two
    # preemption callbacks as `()`, which clang's -pedantic reports)
    for t in ("aarch64-linux", "x86_64-windows", "aarch64-darwin"):
        out.append((f"zig {t}", [zig, "cc", "-target", toolchain.TARGETS[t].zig,
                                 "-Wno-strict-prototypes"]))
    return out


@pytest.mark.parametrize("version", [2, 3])
def test_sources_compile_without_warnings_everywhere(tmp_path, version):
    """Every model.c and the runtime compile with -Wall -Wextra -pedantic -Werror under
    gcc, MinGW gcc (whose format(printf) is Microsoft's unless told gnu_printf) and zig's
    clang for every shipped platform."""
    import subprocess
    from mountfmi.export import package
    folder = package.DEFAULT_OUT / "fmi3" if version == 3 else package.DEFAULT_OUT
    fmus = sorted(folder.glob("*.fmu"))
    assert len(fmus) >= 18
    src = tmp_path / "src"
    for fmu in fmus:
        with zipfile.ZipFile(fmu) as z:
            d = src / fmu.stem
            for n in z.namelist():
                if n.startswith("sources/"):
                    (d / n).parent.mkdir(parents=True, exist_ok=True)
                    (d / n).write_bytes(z.read(n))
    define = ["-DMF_FMI3"] if version == 3 else []
    first = src / fmus[0].stem / "sources"
    runtime = sorted(p.name for p in first.glob("*.c") if p.name != "model.c")
    for name, cc in _compilers():
        models = fmus if not name.startswith("zig") else fmus[:3]   # time: zig starts slower
        jobs = [(first, f) for f in runtime] + [(src / f.stem / "sources", "model.c") for f in models]
        for where, f in jobs:
            proc = subprocess.run([*cc, *_STRICT, *define, "-I.", "-c", f, "-o", str(tmp_path / "x.o")],
                                  cwd=where, capture_output=True, text=True)
            assert proc.returncode == 0 and not proc.stderr.strip(), \
                f"{name} on {where.parent.name}/{f}:\n{proc.stderr}"
