"""rosidl's IDL (``rosidl translate --to idl``: ``module pkg { module msg { struct Name``) as the
DDS IDL ROS 2's middlewares put on the wire: each struct ``pkg::msg::Name`` is
``pkg::msg::dds_::Name_`` (the names rmw_cyclonedds and rmw_fastrtps give
the types), references to them renamed alike, ``@verbatim`` comments dropped
(Cyclone DDS's idlc has no use for them).

    python3 dds_idl.py IN.idl OUT.idl
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

# @verbatim (language="comment", text= "..." "...") with quoted strings that may hold parentheses
VERBATIM = re.compile(r'@verbatim\s*\((?:[^()"]|"(?:[^"\\]|\\.)*")*\)\s*')
# a struct (rosidl's structs hold no braces: constants sit in modules of their own)
STRUCT = re.compile(r"struct (\w+) \{(.*?)\};", re.S)
QUALIFIED = re.compile(r"\b(\w+)::msg::(\w+)\b")


def to_dds(text: str) -> str:
    text = VERBATIM.sub("", text)
    text = QUALIFIED.sub(lambda m: f"{m[1]}::msg::dds_::{m[2]}_", text)
    return STRUCT.sub(lambda m: f"module dds_ {{\n    struct {m[1]}_ {{{m[2]}}};\n    }};", text)


if __name__ == "__main__":
    src, dst = (Path(a) for a in sys.argv[1:3])
    dst.parent.mkdir(parents=True, exist_ok=True)
    dst.write_text(to_dds(src.read_text()))
