"""Model bundles: one versioned, human-readable JSON file with every trained
classifier and threshold plus the configuration used to train them.

Loading never runs code (no pickle): the JSON is parsed, checked field by
field (version, schema, shapes, sizes, finite numbers) and turned into core
objects, which check their own invariants again. A file is refused by its
size (``MAX_BUNDLE_BYTES``), its nesting and its counts (values in the file,
rows and values per matrix, HMM states and symbols) before anything large is
built; its lists of numbers are read straight into float64 arrays, so the
peak memory of a load stays within a few times the file's size.
"""

from __future__ import annotations

import array
import io
import json
import math
import re
from pathlib import Path
from typing import Any

import numpy as np

from . import _core

__all__ = [
    "BUNDLE_FORMAT",
    "BUNDLE_VERSION",
    "BundleError",
    "classifier_from_json",
    "validate_bundle",
    "load_bundle",
    "save_bundle",
    "default_bundle_path",
    "json_depth",
]

BUNDLE_FORMAT = "hri_intent-bundle"
BUNDLE_VERSION = 1
MAX_TRAINING_POINTS = 200_000  # bound on KNN points / support vectors read from a file
MAX_FEATURES = 64
MAX_BUNDLE_BYTES = 64 * 1024 * 1024
MAX_JSON_DEPTH = 32  # nesting of objects / lists; a bundle has 7 ({models{gestures{hmm{<name>{transmat[[row]]
# Numbers in a whole bundle (the shipped one holds 26 thousand), and in one matrix (rows x columns: 200 000
# support vectors of 10 features)
MAX_BUNDLE_VALUES = 4_000_000
MAX_MATRIX_VALUES = 2_000_000
# Lists and objects other than lists of numbers (the shipped bundle has 150; each is a Python object of 60+ bytes
# from as few as 3 bytes of text)
MAX_JSON_CONTAINERS = 100_000
_JSON_STRING = re.compile(r'"[^"\\]*(?:\\.[^"\\]*)*"')
_INNER_LIST = re.compile(r"\[([^\[\]{}\"]*)\]")
# What the reader scans for: a string (skipped whole), an innermost list, a bare Infinity (the mark
# _read_json puts in place of a list it takes out; not -Infinity, which CPython 3.11's scanner leaks 4 bytes
# of per token)
_TOKEN = re.compile(_JSON_STRING.pattern + r'|\[([^\[\]{}"]*)\]|((?<!-)Infinity)')
_MARK = "Infinity"
_BARE_MARK = re.compile(r"(?<!-)Infinity")
_BRACKET_OR_STRING = re.compile(_JSON_STRING.pattern + r"|[\[\]{}]")


class BundleError(ValueError):
    """A model bundle is missing, malformed or does not fit this version."""


# --------------------------------------------------------------- classifiers


def _matrix(obj: dict, key: str, where: str, cols: int | None = None) -> np.ndarray:
    v = obj.get(key)
    if isinstance(v, np.ndarray) and v.ndim == 2:  # a load_bundle matrix: its rows read as one array
        n, widths = v.shape[0], {v.shape[1]}
    elif isinstance(v, list) and all(isinstance(r, list) or (isinstance(r, np.ndarray) and r.ndim == 1) for r in v):
        n, widths = len(v), {len(r) for r in v}
    else:
        n, widths = 0, set()
    if n == 0:
        raise BundleError(f"{where}.{key}: expected a non-empty list of rows")
    if n > MAX_TRAINING_POINTS:
        raise BundleError(f"{where}.{key}: {n} rows exceeds the limit of {MAX_TRAINING_POINTS}")
    if len(widths) != 1:
        raise BundleError(f"{where}.{key}: rows of different lengths {sorted(widths)}")
    (w,) = widths
    if cols is not None and w != cols:
        raise BundleError(f"{where}.{key}: rows have {w} values, expected {cols}")
    if cols is None and not 1 <= w <= MAX_FEATURES:
        raise BundleError(f"{where}.{key}: rows have {w} values, expected 1..{MAX_FEATURES} features")
    if n * w > MAX_MATRIX_VALUES:
        raise BundleError(f"{where}.{key}: {n} x {w} values exceeds a matrix's limit of {MAX_MATRIX_VALUES}")
    a = _numbers(v, f"{where}.{key}")
    return a.reshape(n, w)


def _numbers(v: Any, where: str) -> np.ndarray:
    try:
        a = np.asarray(v, dtype=np.float64)
    except (TypeError, ValueError):
        raise BundleError(f"{where}: expected numbers") from None
    if a.dtype != np.float64 or not np.all(np.isfinite(a)):
        raise BundleError(f"{where}: values must be finite numbers")
    return a


def _int_list(obj: dict, key: str, where: str, length: int | None = None) -> list[int]:
    v = obj.get(key)
    if not isinstance(v, list) or not all(
        isinstance(x, int) and not isinstance(x, bool) and -(2**31) < x < 2**31 for x in v
    ):
        raise BundleError(f"{where}.{key}: expected a list of 32-bit integers")
    if length is not None and len(v) != length:
        raise BundleError(f"{where}.{key}: expected {length} values, got {len(v)}")
    return v


def _float_list(obj: dict, key: str, where: str, length: int) -> list[float]:
    v = obj.get(key)
    if not isinstance(v, (list, np.ndarray)) or len(v) != length:
        raise BundleError(f"{where}.{key}: expected a list of {length} numbers")
    a = _numbers(v, f"{where}.{key}")
    if a.shape != (length,):
        raise BundleError(f"{where}.{key}: expected a flat list of {length} numbers")
    return a.tolist()


def classifier_from_json(obj: Any, where: str = "classifier") -> Any:
    """Build a core KnnClassifier / SvcClassifier from its JSON form (validated)."""
    if not isinstance(obj, dict):
        raise BundleError(f"{where}: expected an object")
    kind = obj.get("type")
    try:
        if kind == "knn":
            X = _matrix(obj, "X", where)
            labels = _int_list(obj, "labels", where, len(X))
            k = obj.get("k")
            if not isinstance(k, int) or isinstance(k, bool) or not 1 <= k <= 64:
                raise BundleError(f"{where}.k: expected an integer in 1..64")
            return _core.KnnClassifier(X, labels, k)
        if kind == "svc":
            if obj.get("kernel", "rbf") != "rbf":
                raise BundleError(f"{where}.kernel: only 'rbf' is supported")
            classes = _int_list(obj, "classes", where)
            nc = len(classes)
            if not 2 <= nc <= 16 or len(set(classes)) != nc:
                raise BundleError(f"{where}.classes: expected 2..16 distinct labels")
            n_support = _int_list(obj, "n_support", where, nc)
            sv = _matrix(obj, "support_vectors", where)
            dual = _matrix(obj, "dual_coef", where, cols=len(sv))
            npair = nc * (nc - 1) // 2
            intercept = _float_list(obj, "intercept", where, npair)
            prob_a = _float_list(obj, "prob_a", where, npair)
            prob_b = _float_list(obj, "prob_b", where, npair)
            gamma = obj.get("gamma")
            if not isinstance(gamma, (int, float)) or isinstance(gamma, bool) or not math.isfinite(gamma) or gamma <= 0:
                raise BundleError(f"{where}.gamma: expected a finite number > 0")
            shape = obj.get("decision_function_shape", "ovr")  # absent: sklearn's default
            if shape not in ("ovr", "ovo"):
                raise BundleError(f"{where}.decision_function_shape: expected 'ovr' or 'ovo'")
            return _core.SvcClassifier(sv, n_support, dual, intercept, prob_a, prob_b, classes, float(gamma), shape)
    except BundleError:
        raise
    except ValueError as e:  # the core's own checks
        raise BundleError(f"{where}: {e}") from None
    raise BundleError(f"{where}.type: expected 'knn' or 'svc', got {kind!r}")


# --------------------------------------------------------------- bundles

_HEAD_REPS = ("thesis_euler", "face_direction")
# The gestures a bundle may hold ("right" = the subject's right arm).
GESTURE_LABELS = ("handshake_right", "handshake_left", "wave_right", "wave_left", "bow", "pray")
_POSTURE_FEATURES = ("shoulder_width_px", "shoulder_width_ratio")


def _section(obj: Any, key: str, where: str) -> dict:
    v = obj.get(key) if isinstance(obj, dict) else None
    if not isinstance(v, dict):
        raise BundleError(f"{where}.{key}: missing or not an object")
    return v


def _threshold(obj: dict, key: str, where: str, lo: float, hi: float) -> float:
    v = obj.get(key)
    if not isinstance(v, (int, float)) or isinstance(v, bool) or not math.isfinite(v) or not lo <= v <= hi:
        raise BundleError(f"{where}.{key}: expected a number in [{lo}, {hi}], got {v!r}")
    return float(v)


def validate_bundle(data: Any) -> dict[str, Any]:
    """Check a parsed bundle and return the core objects it describes.

    Returns ``{"head_pose": {rep: classifier}, "posture": {feature: classifier},
    "gaze_threshold_m": float, "intent_threshold": float, "config": dict}``.
    """
    if not isinstance(data, dict):
        raise BundleError("bundle: expected a JSON object")
    if data.get("format") != BUNDLE_FORMAT:
        raise BundleError(f"bundle.format: expected {BUNDLE_FORMAT!r}, got {data.get('format')!r}")
    version = data.get("version")
    if version != BUNDLE_VERSION:
        raise BundleError(
            f"bundle.version: this hri_intent reads version {BUNDLE_VERSION}, the file is {version!r}; "
            "retrain with `hri-intent train`"
        )
    models = _section(data, "models", "bundle")
    head = _section(models, "head_pose", "bundle.models")
    posture = _section(models, "posture", "bundle.models")
    out: dict[str, Any] = {"head_pose": {}, "posture": {}}
    for rep, n_feat in zip(_HEAD_REPS, (3, 3)):
        if rep in head:
            clf = classifier_from_json(
                _section(head, rep, "bundle.models.head_pose").get("classifier"),
                f"bundle.models.head_pose.{rep}.classifier",
            )
            if clf.n_features != n_feat:
                raise BundleError(
                    f"bundle.models.head_pose.{rep}: classifier takes {clf.n_features} features, expected {n_feat}"
                )
            out["head_pose"][rep] = clf
    for feat in _POSTURE_FEATURES:
        if feat in posture:
            clf = classifier_from_json(
                _section(posture, feat, "bundle.models.posture").get("classifier"),
                f"bundle.models.posture.{feat}.classifier",
            )
            if clf.n_features != 1:
                raise BundleError(
                    f"bundle.models.posture.{feat}: classifier takes {clf.n_features} features, expected 1"
                )
            out["posture"][feat] = clf
    if not out["head_pose"] or not out["posture"]:
        raise BundleError("bundle.models: needs at least one head_pose and one posture model")
    for part in (*out["head_pose"].values(), *out["posture"].values()):
        if 1 not in part.classes:
            raise BundleError("bundle.models: every modality classifier needs the positive class 1")
    out["gaze_threshold_m"] = _threshold(
        _section(models, "gaze", "bundle.models"), "threshold_m", "bundle.models.gaze", 1e-6, 1 - 1e-6
    )
    out["intent_threshold"] = _threshold(
        _section(models, "intent", "bundle.models"), "threshold", "bundle.models.intent", 0.0, 1.0
    )
    cfg = data.get("config", {})
    if not isinstance(cfg, dict):
        raise BundleError("bundle.config: expected an object")
    out["config"] = cfg
    out["gestures"] = _validate_gestures(models["gestures"]) if "gestures" in models else None
    return out


MAX_HMM_STATES = 64


def hmm_from_json(obj: Any, where: str) -> Any:
    """A core DiscreteHmm from its JSON form (validated)."""
    if not isinstance(obj, dict) or obj.get("type") != "categorical_hmm":
        raise BundleError(f"{where}: expected an object with type 'categorical_hmm'")
    start = obj.get("startprob")
    if not isinstance(start, (list, np.ndarray)) or not 1 <= len(start) <= MAX_HMM_STATES:
        raise BundleError(f"{where}.startprob: expected 1..{MAX_HMM_STATES} numbers")
    n = len(start)
    start_a = _numbers(start, f"{where}.startprob")
    trans = _matrix(obj, "transmat", where, cols=n)
    emit = _matrix(obj, "emissionprob", where)
    if trans.shape[0] != n or emit.shape[0] != n:
        raise BundleError(f"{where}: transmat and emissionprob need one row per state ({n})")
    try:
        return _core.DiscreteHmm(start_a.tolist(), trans, emit)
    except ValueError as e:
        raise BundleError(f"{where}: {e}") from None


def _validate_gestures(g: Any) -> dict[str, Any]:
    where = "bundle.models.gestures"
    if not isinstance(g, dict):
        raise BundleError(f"{where}: expected an object")
    segs = {}
    for key, conv in (("segment_classifier", "published"), ("segment_classifier_geometric", "geometric")):
        if key not in g:
            continue
        seg = classifier_from_json(_section(g, key, where).get("classifier"), f"{where}.{key}.classifier")
        if seg.n_features != 5:
            raise BundleError(f"{where}.{key}: takes {seg.n_features} features, expected the 5 segment angles")
        segs[conv] = seg
    if not segs:
        raise BundleError(f"{where}: no segment classifier")
    labels = g.get("labels")
    if (
        not isinstance(labels, list)
        or not labels
        or not all(isinstance(x, str) for x in labels)
        or len(set(labels)) != len(labels)
        or not set(labels) <= set(GESTURE_LABELS)
    ):
        raise BundleError(
            f"{where}.labels: expected distinct gesture names from {list(GESTURE_LABELS)}, got {labels!r}"[:300]
        )
    none = g.get("no_gesture")
    if not isinstance(none, str) or not none or none in labels:
        raise BundleError(f"{where}.no_gesture: expected the no-gesture model's name (a string not among the labels)")
    hmm_section = _section(g, "hmm", where)
    hmms = {}
    for name in [*labels, none]:
        if name not in hmm_section:
            raise BundleError(f"{where}.hmm: no model for {name!r}")
        hmms[name] = hmm_from_json(hmm_section[name], f"{where}.hmm.{name}")
    symbols = {h.n_symbols for h in hmms.values()}
    if len(symbols) != 1:
        raise BundleError(f"{where}.hmm: models disagree on the number of symbols {sorted(symbols)}")
    # how the HMMs' training sequences were prepared (absent: as the end symbol says)
    collapse = g.get("collapse_repeats")
    if collapse is not None and not isinstance(collapse, bool):
        raise BundleError(f"{where}.collapse_repeats: expected true or false")
    return {"segment_classifier": segs, "hmm": hmms, "labels": labels, "no_gesture": none, "collapse_repeats": collapse}


class _Bundle(dict):
    """What :func:`load_bundle` returns. Its ``"raw"`` (the file's JSON as Python lists and numbers) is made
    when first asked for: a bundle's numbers as Python floats take about four times the file's size, and
    the live system never reads them."""

    def __init__(self, lean: Any, **items: Any):
        super().__init__(**items)
        self._lean = lean

    def __missing__(self, key: str) -> Any:
        if key != "raw":
            raise KeyError(key)
        raw = self["raw"] = _as_python(self._lean)
        return raw

    def get(self, key: str, default: Any = None) -> Any:
        return self[key] if key in self or key == "raw" else default

    def __contains__(self, key: object) -> bool:
        return key == "raw" or super().__contains__(key)


def _as_python(node: Any) -> Any:
    if isinstance(node, dict):
        return {k: _as_python(v) for k, v in node.items()}
    if isinstance(node, list):
        return [_as_python(v) for v in node]
    return node.tolist() if isinstance(node, np.ndarray) else node


def load_bundle(path: str | Path | None = None) -> dict[str, Any]:
    """Read and validate a bundle file (default: the one shipped with the package).

    Refused with a BundleError naming the file and the cause, before anything large is built: over
    ``MAX_BUNDLE_BYTES``, more than ``MAX_BUNDLE_VALUES`` numbers (or lists), nested deeper than
    ``MAX_JSON_DEPTH``, not JSON, NaN / Infinity, or any field :func:`validate_bundle` refuses. The
    result also holds ``"raw"``, the file's JSON as Python objects, made on first use."""
    p = Path(path) if path is not None else default_bundle_path()
    try:
        size = p.stat().st_size
    except FileNotFoundError:
        raise BundleError(f"model bundle not found: {p}") from None
    if size > MAX_BUNDLE_BYTES:
        raise BundleError(f"{p}: {size} bytes exceeds the bundle size limit of {MAX_BUNDLE_BYTES}")
    try:
        text = p.read_text(encoding="utf-8")
    except UnicodeDecodeError as e:
        raise BundleError(f"{p}: not valid JSON: {e}") from None
    except OSError as e:
        raise BundleError(f"{p}: cannot read: {e.strerror or e}") from None
    try:
        data = _read_json(text)
        del text
        result = validate_bundle(data)
    except BundleError as e:
        raise BundleError(f"{p}: {e}") from None
    return _Bundle(data, **result, path=str(p))


_PACKED = object()  # where _read_json took an innermost list of numbers out of the text


def _read_json(text: str) -> Any:
    """The JSON ``text`` with every innermost list of numbers (a matrix row, a vector) read straight into
    float64: 8 bytes a number, where Python's floats in lists take 32 and a list per row 60 more. A list
    of such rows is one 2-D array (a view of one buffer). Lists of integers only (labels, classes) stay
    Python lists, so their integer checks hold."""
    commas, lists = text.count(","), text.count("[")
    if max(commas, lists) > MAX_BUNDLE_VALUES:
        raise BundleError(f"about {max(commas, lists)} values, more than a bundle's limit of {MAX_BUNDLE_VALUES}")
    values = np.empty(commas + lists)  # room for every number (a list holds its commas + 1); pages used as filled
    n_values = 0
    lengths = array.array("q")
    out = io.StringIO()
    done = 0
    for m in _TOKEN.finditer(text):
        if m.group(2) is not None:
            raise BundleError(f"values must be finite numbers, got Infinity at {_where(text, m)}")
        numbers = _packable_numbers(m.group(1))
        if numbers is None:
            if m.group(1) is not None and _BARE_MARK.search(m.group(1)):  # a list json.loads reads: no mark in it
                raise BundleError(f"values must be finite numbers, got Infinity at {_where(text, m)}")
            continue
        out.write(text[done : m.start()])
        out.write(_MARK)  # the one JSON token that is now certain to be ours: parse_constant knows it
        done = m.end()
        try:
            values[n_values : n_values + len(numbers)] = numbers
        except OverflowError:  # an integer past any float
            raise BundleError(f"values must be finite numbers, got one too large at {_where(text, m)}") from None
        n_values += len(numbers)
        lengths.append(len(numbers))
    out.write(text[done:])
    packed = out.getvalue()
    del out
    containers = packed.count("[") + packed.count("{")
    if containers > MAX_JSON_CONTAINERS:
        raise BundleError(
            f"{containers} lists and objects besides the lists of numbers, more than a bundle's limit of "
            f"{MAX_JSON_CONTAINERS}"
        )
    depth = json_depth(packed)
    if depth > MAX_JSON_DEPTH:
        raise BundleError(f"JSON nested {depth} levels deep, more than a bundle's limit of {MAX_JSON_DEPTH}")
    try:
        data = json.loads(packed, parse_constant=_constant, object_pairs_hook=_no_duplicate_keys)
    except json.JSONDecodeError as e:
        pos = _original_position(text, e.pos)
        line, column = text.count("\n", 0, pos) + 1, pos - text.rfind("\n", 0, pos)
        raise BundleError(f"not valid JSON: {e.msg}: line {line} column {column} (char {pos})") from None
    except RecursionError:
        raise BundleError("not valid JSON: nested too deeply") from None
    except BundleError:  # a duplicate key
        raise
    except ValueError:  # Python's int-string limit (an integer of over 4300 digits)
        raise BundleError("not valid JSON: a number too long to convert") from None
    rows = _Rows(values[:n_values], lengths)
    data = rows.unpack(data)
    if rows.next != len(lengths):  # every list taken out is back in its place
        raise BundleError("not valid JSON: malformed lists of numbers")
    return data


def _packable_numbers(content: str | None) -> list[float] | None:
    """The numbers of an innermost list's text when it is a JSON list of numbers with one at least not an
    integer (lists of integers stay Python lists); else None (json.loads then reads, or refuses, it)."""
    if content is None or not ("." in content or "e" in content or "E" in content):
        return None
    try:
        numbers, _ = _DECODER.raw_decode(f"[{content}]")
    except ValueError:  # not JSON (json.loads of the whole text says where), or a number too long
        return None
    return numbers if set(map(type, numbers)) <= _NUMBER_TYPES else None


_DECODER = json.JSONDecoder()
_NUMBER_TYPES = {int, float}  # not bool


def _constant(name: str) -> Any:
    """NaN and -Infinity as the floats they name (the checks of each field refuse them by name); Infinity,
    the mark of a list taken out."""
    return _PACKED if name == _MARK else float(name)


def _where(text: str, m: re.Match) -> str:
    line = text.count("\n", 0, m.start()) + 1
    return f"line {line}"


def _original_position(text: str, pos: int) -> int:
    """The place in ``text`` of character ``pos`` of _read_json's packed text."""
    shift = 0  # characters the replacements before ``pos`` removed
    for m in _TOKEN.finditer(text):
        if _packable_numbers(m.group(1)) is None:
            continue
        start = m.start() - shift
        if start > pos:
            break
        if pos < start + len(_MARK):
            return m.start()
        shift += m.end() - m.start() - len(_MARK)
    return pos + shift


def _no_duplicate_keys(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    d = dict(pairs)
    if len(d) != len(pairs):  # a later value would replace an earlier one unseen (and its numbers)
        keys = [k for k, _ in pairs]
        raise BundleError(f"duplicate key {next(k for k in keys if keys.count(k) > 1)!r}")
    return d


class _Rows:
    """The lists _read_json took out, in file order: ``lengths[i]`` numbers each, one after another in
    ``flat``; ``unpack`` puts each back where its mark is."""

    def __init__(self, flat: np.ndarray, lengths: array.array):
        self.flat, self.lengths = flat, lengths
        self.next = 0  # the next list to put back
        self.offset = 0  # its first number in flat

    def take(self, count: int) -> np.ndarray | list[np.ndarray]:
        """The next ``count`` lists: one 2-D array when they are equally long, else each its own."""
        lens = self.lengths[self.next : self.next + count]
        if len(lens) < count:
            raise BundleError("not valid JSON: malformed lists of numbers")
        self.next += count
        start, self.offset = self.offset, self.offset + sum(lens)
        block = self.flat[start : self.offset]
        if min(lens) == max(lens):
            return block.reshape(count, lens[0])
        return np.split(block, np.cumsum(lens[:-1]))

    def unpack(self, node: Any) -> Any:
        if isinstance(node, dict):
            return {k: self.unpack(v) for k, v in node.items()}
        if node is _PACKED:
            return self.take(1)[0]
        if isinstance(node, list):
            if node and all(x is _PACKED for x in node):  # a matrix: rows of numbers
                return self.take(len(node))
            return [self.unpack(x) for x in node]
        return node


def json_depth(text: str) -> int:
    """Deepest nesting of [ ] / { } in a JSON text, brackets inside strings not
    counted; checked before parsing (the parser recurses per level). Memory:
    one match at a time."""
    depth = deepest = 0
    for m in _BRACKET_OR_STRING.finditer(text):
        c = m.group()
        if c == "[" or c == "{":
            depth += 1
            deepest = max(deepest, depth)
        elif c == "]" or c == "}":
            depth -= 1
    return deepest


def save_bundle(data: dict[str, Any], path: str | Path) -> None:
    validate_bundle(data)  # never write a file we could not read back
    text = json.dumps(data, indent=1, allow_nan=False)
    # One line per innermost list of numbers: readable without a line per value.
    text = _INNER_LIST.sub(lambda m: "[" + ", ".join(v.strip() for v in m.group(1).split(",")) + "]", text)
    Path(path).write_text(text + "\n", encoding="utf-8")


def default_bundle_path() -> Path:
    return Path(__file__).parent / "data" / "default_bundle.json"
