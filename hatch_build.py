"""Hatchling build hook: put the project's data inside the wheel (``mountfmi/_data/``).

The repository keeps its layout (``fmus/``, ``modelica/MountFMI/``,
``tests/regression/references/``, ``LICENSE``); the wheel maps them into the package, where
`mountfmi.data` finds them.  The mapping is `mountfmi.data.PACKAGED_LAYOUT`, read from that
module's file (it imports only the standard library), so one table says where each folder
goes.  Editable wheels get nothing: an editable install reads the checkout's own folders.
"""
from __future__ import annotations

import importlib.util
from pathlib import Path

from hatchling.builders.hooks.plugin.interface import BuildHookInterface


def _layout(root: Path) -> dict:
    spec = importlib.util.spec_from_file_location("_mountfmi_data", root / "python" / "mountfmi" / "data.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.PACKAGED_LAYOUT, module.PACKAGED_DIR


class DataHook(BuildHookInterface):
    PLUGIN_NAME = "mountfmi-data"

    def initialize(self, version, build_data):
        if self.target_name != "wheel" or version != "standard":
            return
        root = Path(self.root)
        layout, packaged_dir = _layout(root)
        for packaged, in_checkout in layout.values():
            source = root / in_checkout
            if not source.exists():
                raise FileNotFoundError(f"{source} is missing: the wheel carries it")
            build_data["force_include"][str(source)] = f"mountfmi/{packaged_dir}/{packaged}"
