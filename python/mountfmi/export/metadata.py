"""Who made an FMU, under which licence and with which tools: the attributes every
modelDescription carries (FMI 2 and FMI 3 alike) and the licence file every FMU ships.

The facts have one source each: the version is `mountfmi.__version__`; author and
copyright are LICENSE's copyright line (``Copyright (c) <years>, <holder>``: the holder is
the author); the licence's SPDX identifier is `LICENSE_ID`, which LICENSE's title must
name (a different licence text is an error, not a silently wrong attribute).  Nothing here
depends on the time or the machine, so the FMUs stay byte-reproducible.
"""
from __future__ import annotations

import dataclasses
import re

import casadi
import pymoca

from .. import data
from . import toolchain

__all__ = ["About", "MetadataError", "about", "LICENSE_ID", "LICENSE_ENTRY"]

#: SPDX identifier of the project's licence (the modelDescription's `license`)
LICENSE_ID = "BSD-3-Clause"
#: the licence inside every FMU (FMI 3 section 2.5: documentation/licenses/)
LICENSE_ENTRY = "documentation/licenses/LICENSE.txt"
_TITLE = {"BSD-3-Clause": "BSD 3-Clause License"}   # LICENSE's first line per identifier
_COPYRIGHT = re.compile(r"^Copyright (?:\(c\)|©) [0-9][0-9, \u2013-]*?, (?P<holder>\S.*?)\s*$",
                        re.M)


class MetadataError(ValueError):
    """LICENSE does not say what the modelDescription must (its title, its copyright line)."""


@dataclasses.dataclass(frozen=True)
class About:
    version: str
    author: str
    copyright: str
    license: str            # SPDX identifier
    generation_tool: str
    license_text: str       # LICENSE, as shipped in every FMU

    def attributes(self) -> dict[str, str]:
        """The fmiModelDescription attributes, in the order of the FMI 2 and 3 schemas."""
        return {"author": self.author, "version": self.version, "copyright": self.copyright,
                "license": self.license, "generationTool": self.generation_tool}


def about() -> About:
    """The metadata of the FMUs built now (read afresh: a version bump or a new LICENSE is
    seen by the next build in the same process, as by the freshness check)."""
    from .. import __version__
    path = data.license_file()
    text = path.read_text(encoding="utf-8")
    title = text.lstrip().splitlines()[0].strip() if text.strip() else ""
    if title != _TITLE[LICENSE_ID]:
        raise MetadataError(f"{path} starts with {title!r}, not {_TITLE[LICENSE_ID]!r}: the FMUs "
                            f"declare license=\"{LICENSE_ID}\"; put that licence's text there")
    m = _COPYRIGHT.search(text)
    if m is None:
        raise MetadataError(f"{path} has no line 'Copyright (c) <years>, <holder>': the FMUs "
                            "take their copyright and author from it")
    tool = (f"MountFMI {__version__} (pymoca {pymoca.__version__}, CasADi {casadi.__version__}, "
            f"zig {toolchain.ZIGLANG_VERSION})")
    return About(__version__, m["holder"], m[0].strip(), LICENSE_ID, tool, text)
