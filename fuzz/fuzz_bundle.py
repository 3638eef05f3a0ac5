"""atheris target: the model bundle loader (untrusted JSON)."""

import json
import sys

import atheris

with atheris.instrument_imports():
    from hri_intent.bundle import BundleError, default_bundle_path, validate_bundle

SHIPPED = json.loads(default_bundle_path().read_text())


def mutate(fdp: atheris.FuzzedDataProvider, node, depth=0):
    """Replace one value somewhere in the shipped bundle by a fuzzed one."""
    if depth > 12 or not isinstance(node, (dict, list)) or not node:
        choice = fdp.ConsumeIntInRange(0, 6)
        return [
            None,
            fdp.ConsumeInt(4),
            fdp.ConsumeFloat(),
            fdp.ConsumeUnicode(8),
            [],
            {},
            [fdp.ConsumeFloat()] * fdp.ConsumeIntInRange(0, 40),
        ][choice]
    keys = list(node.keys()) if isinstance(node, dict) else list(range(len(node)))
    k = keys[fdp.ConsumeIntInRange(0, len(keys) - 1)]
    copy = dict(node) if isinstance(node, dict) else list(node)
    if fdp.ConsumeBool() and isinstance(copy, dict):
        del copy[k]
    else:
        copy[k] = mutate(fdp, node[k], depth + 1)
    return copy


def one_input(data: bytes) -> None:
    fdp = atheris.FuzzedDataProvider(data)
    try:
        if fdp.ConsumeBool():
            obj = json.loads(fdp.ConsumeUnicode(4096))
        else:
            obj = mutate(fdp, SHIPPED)
        validate_bundle(obj)
    except (BundleError, json.JSONDecodeError, RecursionError):
        pass


if __name__ == "__main__":
    atheris.instrument_all()  # the editable / installed package is not caught by instrument_imports
    atheris.Setup(sys.argv, one_input)
    atheris.Fuzz()
