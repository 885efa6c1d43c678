"""The catalogue of mounts declared in the Modelica library (export/catalogue.py): what the
shipped classes declare, what the build writes, and each bad declaration's build error.

Bad declarations are made in temporary copies of the library with one annotation edited,
as a user would get them wrong."""
import json
import shutil
import textwrap
import zipfile

import pytest
from fmpy.validation import validate_fmu

from mountfmi import cli
from mountfmi.export import catalogue, frontend, package, transfer

FIVE = {"parallel": ("ParallelMount", "QuarterCarParallel", "TwoMassQuarterCarParallel", "RigParallel"),
        "series": ("SeriesMount", "QuarterCarSeries", "TwoMassQuarterCarSeries", "RigSeries"),
        "typeI": ("ExtendedSeriesTypeI", "QuarterCarTypeI", "TwoMassQuarterCarTypeI", None),
        "typeII": ("ExtendedSeriesTypeII", "QuarterCarTypeII", "TwoMassQuarterCarTypeII", None),
        "typeIII": ("ExtendedSeriesTypeIII", "QuarterCarTypeIII", None, None)}
PKG = package.DEFAULT_PACKAGE
SOURCES = {"sine": "BaseExcitation", "multisine": "BaseMultisine", "random": "BaseRandom",
           "logChirp": "BaseLogChirp", "linearChirp": "BaseLinearChirp", "pulse": "BasePulse",
           "table": "BaseTable", "road": "BaseRoad"}


@pytest.fixture
def library(tmp_path):
    """A copy of the library and an editor of its FMUs/ classes."""
    lib = tmp_path / "MountFMI"
    shutil.copytree(package.DEFAULT_LIBRARY, lib)

    def edit(cls, old, new, count=1):
        path = lib / "FMUs" / f"{cls}.mo"
        text = path.read_text()
        assert text.count(old) == count, (cls, old)
        path.write_text(text.replace(old, new))

    return lib, edit


def add_class(lib, name, text):
    (lib / "FMUs" / f"{name}.mo").write_text(textwrap.dedent(text))
    order = lib / "FMUs" / "package.order"
    order.write_text(order.read_text().rstrip("\n") + f"\n{name}\n")


def catalogue_error(lib):
    with pytest.raises(package.BuildError) as exc:
        package.read_catalogue(frontend.load_library(lib))
    assert "\n" not in str(exc.value)
    return str(exc.value)


def build_error(lib, cls):
    """The error of generating one class's sources (front end, catalogue, transfer)."""
    with pytest.raises(package.BuildError) as exc:
        package.fmu_sources(f"{PKG}.{cls}", frontend.load_library(lib))
    assert "\n" not in str(exc.value)
    return str(exc.value)


# --------------------------------------------------------------------------- the shipped library


def test_the_library_declares_the_five_mounts_and_the_shared_parts():
    cat = package.read_catalogue(frontend.load_library(package.DEFAULT_LIBRARY))
    mounts = cat.mounts()
    # the shipped five first, in package order; a mount added to the library follows
    assert list(mounts)[:len(FIVE)] == list(FIVE)
    for m, idents in FIVE.items():
        assert [mounts[m][r] for r in catalogue.MOUNT_ROLES] == list(idents)
        assert mounts[m]["description"]
    assert cat.roles() == {"body": "Body", "baseExcitation": "BaseExcitation"}
    assert cat.sources() == SOURCES
    assert cat.body_parameters == ("M",)


def test_the_manifest_lists_exactly_the_library_mounts_with_their_fmus():
    out = package.DEFAULT_OUT
    manifest = json.loads((out / "manifest.json").read_text())
    declared = package.read_catalogue(frontend.load_library(package.DEFAULT_LIBRARY)).mounts()
    assert manifest["mounts"] == declared
    assert set(FIVE) <= set(manifest["mounts"])
    assert manifest["roles"] == {"body": "Body", "baseExcitation": "BaseExcitation"}
    for m, entry in manifest["mounts"].items():
        for role in catalogue.MOUNT_ROLES:
            ident = entry[role]
            if m in FIVE:
                assert ident == FIVE[m][catalogue.MOUNT_ROLES.index(role)]
            if ident is None:
                continue
            assert (out / f"{ident}.fmu").is_file() and (out / "fmi3" / f"{ident}.fmu").is_file()
            for key in ("models", "fmi3_models"):
                e = manifest[key][ident]
                assert e["catalogue"] == {"mount": m, "role": role}
                if m in FIVE:   # the shipped mounts are linear (a new one may not be)
                    assert e["linear"] is (True if role in transfer.ROLE_TRANSFER else None)
    for role, ident in manifest["roles"].items():
        want = {"mount": None, "role": role, **({"signal": "sine"} if role == "baseExcitation"
                                                 else {})}
        assert manifest["models"][ident]["catalogue"] == want
        assert manifest["models"][ident]["transfer"] is None
    # the base-motion sources, one per signal, each built in FMI 2 and 3
    assert manifest["sources"] == SOURCES
    for signal, ident in SOURCES.items():
        for key in ("models", "fmi3_models"):
            assert manifest[key][ident]["catalogue"] == {"mount": None, "role": "baseExcitation",
                                                         "signal": signal}


@pytest.mark.parametrize("path", ["SeriesMount.fmu", "fmi3/QuarterCarTypeIII.fmu", "Body.fmu",
                                  "fmi3/RigSeries.fmu", "BaseMultisine.fmu",
                                  "fmi3/BasePulse.fmu", "fmi3/BaseRoad.fmu"])
def test_the_model_description_carries_the_same_declaration(path):
    fmu = package.DEFAULT_OUT / path
    manifest = json.loads((package.DEFAULT_OUT / "manifest.json").read_text())
    entry = manifest["fmi3_models" if path.startswith("fmi3/") else "models"][fmu.stem]
    with zipfile.ZipFile(fmu) as z:
        got = catalogue.from_model_description(z.read("modelDescription.xml"))
    assert got == {k: entry[k] for k in ("catalogue", "linear", "transfer")}


# --------------------------------------------------------------------------- bad declarations


def test_a_role_without_mount_is_an_error(library):
    lib, edit = library
    edit("SeriesMount", 'mount="series", ', "")
    msg = catalogue_error(lib)
    assert msg.startswith(f"{PKG}.SeriesMount:") and 'add mount="<short name>"' in msg


def test_a_mount_without_role_is_an_error(library):
    lib, edit = library
    edit("QuarterCarTypeII", ', role="quarterCar"', "")
    msg = catalogue_error(lib)
    assert msg.startswith(f"{PKG}.QuarterCarTypeII:") and "has no role" in msg
    assert "forceElement, quarterCar, twoMassQuarterCar, rig, body, baseExcitation" in msg


def test_an_unknown_role_lists_the_valid_ones(library):
    lib, edit = library
    edit("SeriesMount", 'role="forceElement"', 'role="forceElemnt"')
    msg = catalogue_error(lib)
    assert f"{PKG}.SeriesMount: unknown role \"forceElemnt\"" in msg
    assert "use one of forceElement, quarterCar, twoMassQuarterCar, rig, body, baseExcitation" in msg


def test_a_misspelt_argument_and_a_shared_role_with_a_mount_are_errors(library):
    lib, edit = library
    edit("Body", 'role="body"', 'rol="body"')
    assert "unknown argument 'rol'" in catalogue_error(lib)
    edit("Body", 'rol="body"', 'mount="series", role="body"')
    msg = catalogue_error(lib)
    assert msg.startswith(f"{PKG}.Body:") and 'remove mount="series"' in msg


def test_two_classes_claiming_one_mount_and_role_name_both(library, tmp_path):
    lib, edit = library
    edit("ExtendedSeriesTypeI", 'mount="typeI"', 'mount="series"')
    msg = catalogue_error(lib)
    assert (f"{PKG}.SeriesMount and {PKG}.ExtendedSeriesTypeI both declare "
            'mount="series", role="forceElement"') in msg
    # building one class still sees the whole package
    with pytest.raises(package.BuildError, match="both declare"):
        package.build_all(lib, tmp_path / "out", ["Body"], platforms="host")
    assert not (tmp_path / "out").exists()


def test_two_bodies_are_an_error(library):
    lib, edit = library
    edit("BaseExcitation", 'role="baseExcitation", signal="sine"', 'role="body"')
    assert f"{PKG}.Body and {PKG}.BaseExcitation both declare role=\"body\"" in catalogue_error(lib)


def test_source_signals_are_checked(library):
    lib, edit = library
    edit("BasePulse", 'signal="pulse"', 'signal="hammer"')
    msg = catalogue_error(lib)
    assert msg.startswith(f"{PKG}.BasePulse: unknown signal 'hammer'")
    assert "sine, multisine, random, logChirp, linearChirp, pulse, table" in msg
    edit("BasePulse", 'signal="hammer"', 'signal="sine"')
    assert (f"{PKG}.BaseExcitation and {PKG}.BasePulse both declare "
            'role="baseExcitation", signal="sine"') in catalogue_error(lib)
    edit("BasePulse", 'role="baseExcitation", signal="sine"', 'role="body", signal="pulse"')
    assert 'signal="pulse" is for role="baseExcitation" only' in catalogue_error(lib)


def test_a_source_without_signal_is_the_sine(library):
    lib, edit = library
    edit("BaseExcitation", ', signal="sine"', "")
    cat = package.read_catalogue(frontend.load_library(lib))
    assert cat.sources()["sine"] == "BaseExcitation"
    assert cat.roles()["baseExcitation"] == "BaseExcitation"


def test_a_missing_output_of_the_role_is_named(library):
    lib, edit = library
    edit("QuarterCarSeries", "output Real f_mount(", "output Real f_body_mount(")
    edit("QuarterCarSeries", "f_mount = car.f_body;", "f_body_mount = car.f_body;")
    msg = build_error(lib, "QuarterCarSeries")
    assert msg.startswith(f'{PKG}.QuarterCarSeries (__MountFMI(role="quarterCar")) does not have '
                          "output f_mount")
    assert "inputs s_base, v_base; outputs s_body, v_body, a_body, f_mount; parameter M" in msg


def test_a_body_without_its_interface_is_named(library):
    lib, edit = library
    edit("Body", "parameter Real M(", "parameter Real m_body(")
    edit("Body", "mass(m=M)", "mass(m=m_body)")
    msg = build_error(lib, "Body")
    assert 'Body (__MountFMI(role="body")) does not have parameter M' in msg


def test_a_force_element_with_another_input_or_without_input_derivatives(library):
    lib, edit = library
    edit("SeriesMount", ", inputDerivatives(s_a = v_a, s_b = v_b)", "")
    msg = build_error(lib, "SeriesMount")
    assert "must declare its velocity inputs as derivatives" in msg
    assert "add inputDerivatives(s_a = v_a, s_b = v_b)" in msg
    edit("ParallelMount", 'input Real v_a(', 'input Real w_a(unit="m/s"); input Real v_a(')
    msg = build_error(lib, "ParallelMount")
    assert "has the input w_a, which a forceElement does not have" in msg


def test_a_force_element_parameter_named_like_the_body_mass_is_an_error(library):
    lib, edit = library
    edit("SeriesMount", '  input Real s_a(', '  parameter Real M = 1 "a mass";\n  input Real s_a(')
    msg = build_error(lib, "SeriesMount")
    assert msg.startswith(f'{PKG}.SeriesMount (__MountFMI(role="forceElement")): the parameter M '
                          "clashes with parameter M of Body")
    assert "rename it" in msg


def test_a_force_element_that_is_not_a_mount_between_two_flanges(library):
    lib, edit = library
    edit("ParallelMount", "f_b = -mount.flange_b.f;", "f_b = -mount.flange_b.f + K*s_a;")
    msg = build_error(lib, "ParallelMount")
    assert "not a mount between two flanges" in msg
    lib2 = lib.parent / "second" / "MountFMI"
    shutil.copytree(package.DEFAULT_LIBRARY, lib2)
    p = lib2 / "FMUs" / "SeriesMount.mo"
    p.write_text(p.read_text().replace("f_a = -mount.flange_a.f;", "f_a = -2*mount.flange_a.f;"))
    assert "f_a is not -f_b" in build_error(lib2, "SeriesMount")


# --------------------------------------------------------------------------- new classes

PLAIN = '''\
within MountFMI.FMUs;
model PlainSpring "A spring between two prescribed positions, outside the catalogue"
  parameter Real K = 1000 "stiffness";
  input Real s_a "base";
  input Real s_b "body";
  output Real f_b "force on the body";
equation
  f_b = -K*(s_b - s_a);
  annotation(experiment(StopTime=1));
end PlainSpring;
'''

PROGRESSIVE = '''\
within MountFMI.FMUs;
model ProgressiveMount "Progressive spring K (1 + (z/s0)^2) beside a damper C, as a force element"
  parameter Real K(unit="N/m", min=0) = 16000 "Spring stiffness at zero deflection";
  parameter Real s0(unit="m", min=0) = 0.05 "Deflection at which the stiffness has doubled";
  parameter Real C(unit="N.s/m", min=0) = 1000 "Damper coefficient";
  input Real s_a(unit="m") "Position of the base flange";
  input Real v_a(unit="m/s") "Velocity of the base flange, der(s_a)";
  input Real s_b(unit="m") "Position of the body flange";
  input Real v_b(unit="m/s") "Velocity of the body flange, der(s_b)";
  output Real f_a(unit="N") "Force on the base";
  output Real f_b(unit="N") "Force on the body";
  Real z(unit="m") "Deflection";
equation
  z = s_b - s_a;
  f_b = -(K*z*(1 + (z/s0)^2) + C*(v_b - v_a));
  f_a = -f_b;
  annotation(__MountFMI(mount="progressive", role="forceElement", inputDerivatives(s_a = v_a, s_b = v_b)),
    experiment(StopTime=1));
end ProgressiveMount;
'''

# A standard linear solid (Zener): spring Kp beside (spring K in series with damper C),
# built from the library's components like the shipped mounts.
ZENER = '''\
within MountFMI.Mounts;
model Zener "Standard linear solid: spring Kp beside (spring K - node - damper C)"
  extends MountFMI.Interfaces.PartialMount;
  parameter Real K(unit="N/m", min=0) = 16000 "Series spring";
  parameter Real C(unit="N.s/m", min=0) = 1000 "Series damper";
  parameter Real Kp(unit="N/m", min=0) = 4000 "Parallel spring";
  MountFMI.Components.Spring springK(c=K) "Series spring, body side";
  MountFMI.Components.Damper damperC(d=C) "Series damper, base side";
  MountFMI.Components.Spring springKp(c=Kp) "Parallel spring";
equation
  connect(flange_b, springK.flange_b);
  connect(springK.flange_a, damperC.flange_b);
  connect(damperC.flange_a, flange_a);
  connect(flange_a, springKp.flange_a);
  connect(springKp.flange_b, flange_b);
end Zener;
'''


def _zener_wrappers(lib):
    (lib / "Mounts" / "Zener.mo").write_text(ZENER)
    order = lib / "Mounts" / "package.order"
    order.write_text(order.read_text().rstrip("\n") + "\nZener\n")
    fe = (package.DEFAULT_LIBRARY / "FMUs" / "SeriesMount.mo").read_text()
    fe = (fe.replace('model SeriesMount "Series mount (body - K - node - C - base)',
                     'model ZenerMount "Zener mount (Kp beside K - node - C)').replace("end SeriesMount", "end ZenerMount")
          .replace('mount="series"', 'mount="zener"')
          .replace("MountFMI.Mounts.SeriesMount mount(K=K, C=C)",
                   "MountFMI.Mounts.Zener mount(K=K, C=C, Kp=Kp)")
          .replace("  input Real s_a(", '  parameter Real Kp(unit="N/m", min=0) = 4000 "Parallel spring";\n  input Real s_a('))
    add_class(lib, "ZenerMount", fe)
    qc = (package.DEFAULT_LIBRARY / "FMUs" / "QuarterCarSeries.mo").read_text()
    qc = (qc.replace("model QuarterCarSeries", "model QuarterCarZener")
          .replace("end QuarterCarSeries;", "end QuarterCarZener;")
          .replace('mount="series"', 'mount="zener"')
          .replace("MountFMI.Mounts.SeriesMount(K=K, C=C)", "MountFMI.Mounts.Zener(K=K, C=C, Kp=Kp)")
          .replace("  input Real s_base(", '  parameter Real Kp(unit="N/m", min=0) = 4000 "Parallel spring";\n  input Real s_base('))
    add_class(lib, "QuarterCarZener", qc)


def test_new_mounts_written_in_modelica_only_build_into_the_catalogue(library, tmp_path):
    import numpy as np
    lib, _ = library
    add_class(lib, "ProgressiveMount", PROGRESSIVE)
    add_class(lib, "PlainSpring", PLAIN)
    _zener_wrappers(lib)
    out = tmp_path / "fmus"
    names = ["ProgressiveMount", "PlainSpring", "ZenerMount", "QuarterCarZener"]
    results = package.build_all(lib, out, names, fmi_version=(2, 3), platforms="host")
    assert len(results) == 8
    manifest = json.loads((out / "manifest.json").read_text())
    for key in ("models", "fmi3_models"):
        prog, plain = manifest[key]["ProgressiveMount"], manifest[key]["PlainSpring"]
        assert prog["catalogue"] == {"mount": "progressive", "role": "forceElement"}
        assert prog["linear"] is False and prog["transfer"] is None
        assert plain["catalogue"] is None and plain["linear"] is None and plain["transfer"] is None
    shipped = package.read_catalogue(frontend.load_library(package.DEFAULT_LIBRARY)).mounts()
    assert list(manifest["mounts"]) == [*shipped, "progressive", "zener"]
    assert manifest["mounts"]["progressive"]["forceElement"] == "ProgressiveMount"
    assert manifest["mounts"]["zener"] == {
        "description": "Zener mount (Kp beside K - node - C) as a force element: flange "
                       "motion in, forces out", "forceElement": "ZenerMount",
        "quarterCar": "QuarterCarZener", "twoMassQuarterCar": None, "rig": None}
    for path in [out / "ProgressiveMount.fmu", out / "fmi3" / "ProgressiveMount.fmu",
                 out / "PlainSpring.fmu", out / "ZenerMount.fmu"]:
        assert validate_fmu(str(path)) == []
    with zipfile.ZipFile(out / "ProgressiveMount.fmu") as z:
        md = z.read("modelDescription.xml").decode()
    assert '<Catalogue mount="progressive" role="forceElement" linear="false" />' in md
    assert "TransferFunction" not in md
    with zipfile.ZipFile(out / "PlainSpring.fmu") as z:
        md = z.read("modelDescription.xml").decode()
    assert "Catalogue" not in md and catalogue.from_model_description(md) is None
    # the derived references of the new linear mount against closed forms written here
    rng = np.random.default_rng(7)
    s = 2j * np.pi * np.logspace(-2, 3, 300)
    k_stored = manifest["models"]["ZenerMount"]["transfer"]
    T_stored = manifest["models"]["QuarterCarZener"]["transfer"]
    assert k_stored["parameters"] == ["K", "C", "Kp"]
    for _ in range(5):
        p = {"M": 250 * 10 ** rng.uniform(-1, 1), "K": 16000 * 10 ** rng.uniform(-1, 1),
             "C": 1000 * 10 ** rng.uniform(-1, 1), "Kp": 4000 * 10 ** rng.uniform(-1, 1)}
        k = p["Kp"] + p["K"] * p["C"] * s / (p["K"] + p["C"] * s)
        T = k / (p["M"] * s ** 2 + k)
        assert np.max(np.abs(transfer.evaluate(k_stored, s, **p) / k - 1)) < 1e-12
        assert np.max(np.abs(transfer.evaluate(T_stored, s, **p) / T - 1)) < 1e-12


def test_the_manifest_fields_are_checked_for_freshness(tmp_path):
    fmus = tmp_path / "fmus"
    (fmus / "fmi3").mkdir(parents=True)
    for rel in ("SeriesMount.fmu", "fmi3/SeriesMount.fmu", "manifest.json"):
        shutil.copy(package.DEFAULT_OUT / rel, fmus / rel)
    assert package.check_fresh(fmus, models=["SeriesMount"], compare_binaries=False) == []
    manifest = json.loads((fmus / "manifest.json").read_text())
    manifest["models"]["SeriesMount"]["transfer"]["numerator"] = ["C*K", "1"]
    manifest["mounts"]["series"]["quarterCar"] = "QuarterCarParallel"
    (fmus / "manifest.json").write_text(json.dumps(manifest))
    problems = package.check_fresh(fmus, models=["SeriesMount"], compare_binaries=False)
    assert problems == [
        "manifest.json: the entry of SeriesMount is stale (transfer) -- run "
        "`python -m mountfmi build SeriesMount`",
        'manifest.json: the catalogue\'s "mounts" is not what the library declares now -- '
        "run `python -m mountfmi build`"]


def test_build_without_fmi_builds_both_versions(tmp_path, capsys):
    out = tmp_path / "fmus"
    assert cli.main(["build", "BaseExcitation", "--out", str(out), "--platforms", "host"]) == 0
    assert (out / "BaseExcitation.fmu").is_file() and (out / "fmi3" / "BaseExcitation.fmu").is_file()
    capsys.readouterr()
    assert cli.main(["build", "--list"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert any(line.split()[:2] == ["QuarterCarTypeIII", "typeIII/quarterCar"] for line in lines)
    assert any(line.split()[:2] == ["Body", "body"] for line in lines)
