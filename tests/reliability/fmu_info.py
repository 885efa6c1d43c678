"""Extracting the checked-in FMUs once and reading what the reliability tests need."""

import os
import pathlib
import xml.etree.ElementTree as ET
import zipfile

REPO = pathlib.Path(__file__).resolve().parents[2]
#: The FMUs under test: the checked-in ones, or MOUNTFMI_FUZZ_FMU_DIR (a folder made by
#: `python -m mountfmi build ... --platforms host --out DIR`, to fuzz another runtime)
FMU_DIR = pathlib.Path(os.environ.get("MOUNTFMI_FUZZ_FMU_DIR") or REPO / "fmus")
FMI2_FMUS = sorted(p.stem for p in FMU_DIR.glob("*.fmu"))
FMI3_FMUS = sorted(p.stem for p in (FMU_DIR / "fmi3").glob("*.fmu"))


def extract(name, dest):
    """Unzips fmus/<name>.fmu into dest/<name> (once) and returns a dict of facts."""
    root = pathlib.Path(dest) / name
    if not root.exists():
        with zipfile.ZipFile(FMU_DIR / (name + ".fmu")) as z:
            z.extractall(root)
    md = ET.parse(root / "modelDescription.xml").getroot()
    cs = md.find("CoSimulation")
    ident = cs.get("modelIdentifier")
    svs = md.find("ModelVariables").findall("ScalarVariable")
    vrs = [int(v.get("valueReference")) for v in svs]
    by_cau = lambda c: [int(v.get("valueReference")) for v in svs if v.get("causality") == c]
    der_idx = [int(u.get("index")) for u in md.find("ModelStructure/Derivatives") or []]
    derivatives = [vrs[i - 1] for i in der_idx]
    states = [vrs[int(svs[i - 1].find("Real").get("derivative")) - 1] for i in der_idx]
    outs = [vrs[int(u.get("index")) - 1] for u in md.find("ModelStructure/Outputs") or []]
    starts = {int(v.get("valueReference")): float(v.find("Real").get("start"))
              for v in svs if v.find("Real") is not None and v.find("Real").get("start")}
    return {
        "name": name, "root": str(root), "guid": md.get("guid"),
        "so": str(root / "binaries" / "linux64" / (ident + ".so")),
        "model": {"vrs": vrs, "nx": len(states), "inputs": by_cau("input"),
                  "outputs": outs, "states": states, "derivatives": derivatives,
                  "parameters": by_cau("parameter"),
                  # what an importer passes (BaseTable reads its record from there)
                  "resources": (root / "resources").as_uri() + "/"},
        "starts": starts,
        "names": {int(v.get("valueReference")): v.get("name") for v in svs},
    }


def extract3(name, dest):
    """The same facts for fmus/fmi3/<name>.fmu (FMI 3.0 model description)."""
    root = pathlib.Path(dest) / ("fmi3-" + name)
    if not root.exists():
        with zipfile.ZipFile(FMU_DIR / "fmi3" / (name + ".fmu")) as z:
            z.extractall(root)
    md = ET.parse(root / "modelDescription.xml").getroot()
    ident = md.find("CoSimulation").get("modelIdentifier")
    fvs = list(md.find("ModelVariables"))
    vrs = [int(v.get("valueReference")) for v in fvs]
    by_cau = lambda c: [int(v.get("valueReference")) for v in fvs if v.get("causality") == c]
    ms = md.find("ModelStructure")
    derivatives = [int(u.get("valueReference")) for u in ms.findall("ContinuousStateDerivative")]
    of = {int(v.get("valueReference")): v for v in fvs}
    states = [int(of[d].get("derivative")) for d in derivatives]
    outs = [int(u.get("valueReference")) for u in ms.findall("Output")]
    return {
        "name": name, "root": str(root), "guid": md.get("instantiationToken"),
        "so": str(root / "binaries" / "x86_64-linux" / (ident + ".so")),
        "model": {"vrs": vrs, "nx": len(states), "inputs": by_cau("input"),
                  "outputs": outs, "states": states, "derivatives": derivatives,
                  "parameters": by_cau("parameter"),
                  "resources": str(root / "resources") + os.sep},
    }
