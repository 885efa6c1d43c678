"""CI's freshness check: the checked-in FMUs are what modelica/ and the exporter make now.

Regenerating the sources is cheap and byte-exact (deterministic exporter); the binaries of
every platform are rebuilt with the pinned zig and compared byte for byte (the build is
reproducible), which catches a stale cross binary as well as a foreign one.
"""
import shutil
import zipfile

from mountfmi.export import package


def test_checked_in_fmus_are_fresh():
    problems = package.check_fresh()
    assert not problems, "\n".join(problems)


def test_a_changed_model_is_reported_stale_with_the_fix(tmp_path):
    lib = tmp_path / "MountFMI"
    shutil.copytree(package.DEFAULT_LIBRARY, lib)
    body = lib / "FMUs" / "Body.mo"
    body.write_text(body.read_text().replace("= 250", "= 251", 1))
    problems = package.check_fresh(library=lib, compare_binaries=False)
    assert len(problems) == 1 and problems[0].startswith("Body.fmu is stale")
    assert "python -m mountfmi build Body" in problems[0]


def test_a_tampered_binary_is_caught(tmp_path):
    fmus = tmp_path / "fmus"
    shutil.copytree(package.DEFAULT_OUT, fmus)
    # Replace the Body binary by the one of a Body built with another mass: sources and
    # modelDescription still match, only the binary's results differ.
    lib = tmp_path / "MountFMI"
    shutil.copytree(package.DEFAULT_LIBRARY, lib)
    body = lib / "FMUs" / "Body.mo"
    body.write_text(body.read_text().replace("mass(m=M)", "mass(m=2*M)", 1))
    other = package.build_all(lib, tmp_path / "other", ["Body"])[0].path
    so = "binaries/linux64/Body.so"
    with zipfile.ZipFile(other) as z:
        foreign = z.read(so)
    with zipfile.ZipFile(fmus / "Body.fmu") as z:
        entries = {n: z.read(n) for n in z.namelist()}
    entries[so] = foreign
    with zipfile.ZipFile(fmus / "Body.fmu", "w") as z:
        for n, data in entries.items():
            z.writestr(n, data)
    problems = package.check_fresh(fmus, models=["Body"])
    assert problems and problems[0].startswith("Body.fmu is stale: binaries/linux64/Body.so differ")
    assert "python -m mountfmi build Body" in problems[0]


def test_a_stale_cross_binary_is_caught_with_the_command_that_refreshes_it(tmp_path):
    fmus = tmp_path / "fmus"
    shutil.copytree(package.DEFAULT_OUT, fmus)
    dll = "binaries/x86_64-windows/SeriesMount.dll"
    path = fmus / "fmi3" / "SeriesMount.fmu"
    with zipfile.ZipFile(path) as z:
        entries = {n: z.read(n) for n in z.namelist()}
    data = bytearray(entries[dll])
    data[len(data) // 2] ^= 1    # one bit anywhere in the Windows binary
    entries[dll] = bytes(data)
    with zipfile.ZipFile(path, "w") as z:
        for n, d in entries.items():
            z.writestr(n, d)
    problems = package.check_fresh(fmus, models=["SeriesMount"])
    assert problems == [f"fmi3/SeriesMount.fmu is stale: {dll} differ from a rebuild with the "
                        f"pinned toolchain (ziglang 0.17.1) -- run `python -m mountfmi build "
                        f"--fmi 3 SeriesMount`"]


def test_a_missing_toolchain_is_one_message_naming_the_pip_package(monkeypatch):
    from mountfmi.export import toolchain
    monkeypatch.setattr(toolchain, "_ZIG", None)
    monkeypatch.setitem(__import__("sys").modules, "ziglang", None)   # import fails
    with __import__("pytest").raises(toolchain.ToolchainError, match=r"pip install ziglang==0\.17\.1"):
        toolchain.zig()
    problems = package.check_fresh(models=["Body"])
    assert problems[-1].startswith("cannot check the binaries:") and "ziglang==0.17.1" in problems[-1]


def test_build_is_deterministic(tmp_path, monkeypatch):
    # the model's code compiled twice, not the second time from the object cache
    monkeypatch.setenv("MOUNTFMI_OBJECT_CACHE", "0")
    a = package.build_all(package.DEFAULT_LIBRARY, tmp_path / "a", ["SeriesMount"])[0].path
    b = package.build_all(package.DEFAULT_LIBRARY, tmp_path / "b", ["SeriesMount"])[0].path
    assert a.read_bytes() == b.read_bytes()


def test_generated_code_does_not_depend_on_the_hash_seed():
    # set iteration order follows PYTHONHASHSEED; the generated code must not
    import os
    import subprocess
    import sys
    code = ("import hashlib;from mountfmi.export import frontend, package;"
            "t=frontend.load_library(package.DEFAULT_LIBRARY);"
            "print(*[hashlib.sha256(package.fmu_sources(n, t)[0].model_c.encode()).hexdigest()"
            " for n in ['MountFMI.FMUs.ExtendedSeriesTypeI','MountFMI.FMUs.QuarterCarTypeIII']])")
    outs = {subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                           env={**os.environ, "PYTHONHASHSEED": seed}).stdout for seed in ("1", "2", "3")}
    assert len(outs) == 1


def test_the_whole_manifest_is_what_a_build_writes(tmp_path, monkeypatch):
    """The manifest is the catalogue: besides each entry, its record of what built the
    folder ("built_from": library, exporter, version and licence) and of the pinned tools
    ("generator") are checked, and no entry carries a field a build does not write."""
    import json
    fmus = tmp_path / "fmus"
    (fmus / "fmi3").mkdir(parents=True)
    keep = ("Body", "SeriesMount")
    manifest = json.loads((package.DEFAULT_OUT / "manifest.json").read_text())
    for key in ("models", "fmi3_models"):
        manifest[key] = {k: v for k, v in manifest[key].items() if k in keep}
    for m in keep:
        shutil.copy(package.DEFAULT_OUT / f"{m}.fmu", fmus)
        shutil.copy(package.DEFAULT_OUT / "fmi3" / f"{m}.fmu", fmus / "fmi3")
    monkeypatch.setattr(package, "list_models", lambda tree, pkg=package.DEFAULT_PACKAGE:
                        [f"{package.DEFAULT_PACKAGE}.{m}" for m in keep])

    def check(edit):
        m = json.loads(json.dumps(manifest))
        edit(m)
        (fmus / "manifest.json").write_text(json.dumps(m))
        return package.check_fresh(fmus, compare_binaries=False)

    assert check(lambda m: None) == []
    assert manifest["built_from"] == package.built_from()
    assert all("exporter_sha256" not in e for e in manifest["models"].values())
    problems = check(lambda m: m["built_from"].update(exporter_sha256="0" * 64))
    assert problems == ['manifest.json: "built_from" is not the library, exporter, version and '
                        'licence now (the FMUs are byte-fresh; the record of what built them is '
                        'not) -- run `python -m mountfmi build`']
    problems = check(lambda m: m["generator"].update(sympy="1.0"))
    assert len(problems) == 1 and "sympy 1.0 (installed: 1.14.0)" in problems[0]
    problems = check(lambda m: m["models"]["Body"].update(library_sha256="x"))
    assert problems == ["manifest.json: the entry of Body is stale (unknown field "
                        "library_sha256) -- run `python -m mountfmi build Body`"]
