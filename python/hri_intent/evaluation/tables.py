"""Summaries and text tables of the evaluations' results, the gestures' and the footage's, on one table writer.

Gestures (:func:`summarise_gestures` over the match records of
:func:`.matching.score_matches`): per gesture recall (repetitions whose
matched event has the right label), precision (events with that label that
are right), latencies, and the confusion matrix (rows: the true gesture or
"none" for events matching no repetition; columns: the reported gesture or
"missed"). Footage (:func:`summarise_footage` over the per-item results of
:func:`.footage.evaluate_item`): intent recall and precision over persons,
wrong engagements, id switches and gesture events; and, when the manifest
gives persons a category, the same by category
(:func:`summarise_footage_categories`).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from .labels import GESTURE_NAMES, MISSED, NONE, swap_side

__all__ = [
    "rate",
    "format_number",
    "text_table",
    "summarise_gestures",
    "format_gesture_table",
    "format_latency",
    "summarise_footage",
    "summarise_footage_categories",
    "format_footage_category_table",
    "format_footage_table",
]


# ------------------------------------------------------------------ shared


def rate(hits, total, empty=None):
    """``hits / total``; ``empty`` when there is nothing to count (a recall
    without cases, a precision without reports)."""
    return hits / total if total else empty


def format_number(v) -> str:
    """Two decimals; a figure that could not be measured (None) as "-"."""
    return "-" if v is None else f"{v:.2f}"


def text_table(header: Sequence[str], rows: Iterable[Sequence[str]], *, markdown: bool) -> list[str]:
    """The lines of a table of strings: Markdown (``| a | b |``, a ``|---|`` rule
    under the header, an empty cell ``| |``) or plain (columns padded to their
    widest cell, two spaces apart, a rule of dashes under the header)."""
    table = [list(header), *(list(r) for r in rows)]
    if markdown:
        lines = ["|" + "|".join(f" {c} " if c else " " for c in row) + "|" for row in table]
        rule = "|" + "---|" * len(header)
    else:
        widths = [max(len(row[i]) for row in table) for i in range(len(header))]
        lines = ["  ".join(c.ljust(w) for c, w in zip(row, widths)) for row in table]
        rule = "  ".join("-" * w for w in widths)
    return [lines[0], rule, *lines[1:]]


# ------------------------------------------------------------------ gestures


def summarise_gestures(results: list[dict], labels=GESTURE_NAMES) -> dict:
    """Per-gesture recall / precision / latencies and the confusion matrix over fold results."""
    rows, cols = [*labels, NONE], [*labels, MISSED]
    conf = np.zeros((len(rows), len(cols)), int)
    lat_end: dict[str, list[float]] = {g: [] for g in labels}
    lat_rec: dict[str, list[float]] = {g: [] for g in labels}
    for r in results:
        for m in r["matches"]:
            true = m["true"] if m["true"] is not None else NONE
            got = m["label"] if m["label"] is not None else MISSED
            if true not in rows or got not in cols:
                continue
            conf[rows.index(true), cols.index(got)] += 1
            if m["true"] is not None and m["label"] == m["true"]:
                lat_end[true].append(m["latency_end_s"])
                lat_rec[true].append(m["latency_recognisable_s"])
    per = {}
    for i, g in enumerate(labels):
        reps = int(conf[i].sum())
        reported = int(conf[:, i].sum())
        per[g] = {
            "repetitions": reps,
            "events": reported,
            "right": int(conf[i, i]),
            "recall": rate(conf[i, i], reps),
            "precision": rate(conf[i, i], reported),
            "latency_end_s_median": float(np.median(lat_end[g])) if lat_end[g] else None,
            "latency_end_s_max": float(np.max(lat_end[g])) if lat_end[g] else None,
            "latency_recognisable_s_median": float(np.median(lat_rec[g])) if lat_rec[g] else None,
            "latency_recognisable_s_max": float(np.max(lat_rec[g])) if lat_rec[g] else None,
        }
    return {"per_gesture": per, "confusion": {"rows": rows, "columns": cols, "counts": conf.tolist()}}


def _as_recorded(report: dict, perturbation: str, gesture: str) -> dict:
    """A perturbation's figures for the gesture as recorded: in a mirrored run
    it is seen with the other arm, so they are the other side's (wave_right: wave_left)."""
    mirrored = "mirror" in perturbation.split(",")
    return report["perturbations"][perturbation]["per_gesture"][swap_side(gesture) if mirrored else gesture]


def format_gesture_table(report: dict) -> str:
    """Recall / precision per gesture (rows, as recorded) and perturbation
    (columns); in a mirrored column the row's gesture is seen with the other
    arm, so the cell is the other side's figure (wave_right row: wave_left)."""
    perts = list(report["perturbations"])
    present_g = [g for g in GESTURE_NAMES if any(_as_recorded(report, p, g)["repetitions"] for p in perts)]
    rows = []
    for g in present_g:
        reps = max(
            _as_recorded(report, p, g)["repetitions"] // report["perturbations"][p].get("runs", 1) for p in perts
        )
        cells = [
            f"{format_number(m['recall'])} / {format_number(m['precision'])}"
            for m in (_as_recorded(report, p, g) for p in perts)
        ]
        rows.append([g, str(reps), *cells])
    fp = [sum(c for c in report["perturbations"][p]["confusion"]["counts"][-1]) for p in perts]
    rows.append(["false events (no repetition)", "", *(str(v) for v in fp)])
    return "\n".join(text_table(["gesture", "reps", *perts], rows, markdown=True))


def format_latency(report: dict) -> str:
    """Per gesture and perturbation: latency (s) of the right events from the
    repetition's end (median / max) and from its recognisable point (median)."""
    perts = list(report["perturbations"])
    present_g = [g for g in GESTURE_NAMES if any(_as_recorded(report, p, g)["repetitions"] for p in perts)]
    rows = []
    for g in present_g:
        cells = [
            f"{format_number(m['latency_end_s_median'])} / {format_number(m['latency_end_s_max'])}, "
            f"{format_number(m['latency_recognisable_s_median'])}"
            for m in (_as_recorded(report, p, g) for p in perts)
        ]
        rows.append([g, *cells])
    return "\n".join(text_table(["latency (s): end med / max, recognisable med", *perts], rows, markdown=True))


# ------------------------------------------------------------------ footage


def summarise_footage(results: list[dict[str, Any]]) -> dict[str, Any]:
    """Counts over a manifest's items: intent recall and precision over
    persons, wrong engagements, id switches, gesture events."""
    should = [p for r in results for p in r["persons"] if p["should_engage"]]
    engaged = [p for r in results for p in r["persons"] if p["engaged_s"] is not None]
    right = [p for p in engaged if p["wrong_engagements"] == 0]  # engaged only while facing
    unlisted = sum(r["unlisted_engagements"] for r in results)
    n_engaged = len(engaged) + unlisted
    return {
        "persons": sum(len(r["persons"]) for r in results),
        "should_engage": len(should),
        "engaged_on_time": sum(p["on_time"] for p in should),
        "recall": rate(sum(p["on_time"] for p in should), len(should), float("nan")),
        "engaged": n_engaged,
        "precision": rate(len(right), n_engaged, float("nan")),
        "wrong_engagements": sum(p["wrong_engagements"] for r in results for p in r["persons"]) + unlisted,
        "id_switches": sum(p["id_switches"] for r in results for p in r["persons"]),
        "gesture_events": sum(len(r["gestures"]) for r in results),
        "gestures": summarise_footage_gestures(results),
        "categories": summarise_footage_categories(results),
    }


NO_CATEGORY = "(none)"


def summarise_footage_categories(results: list[dict[str, Any]]) -> dict[str, dict[str, Any]]:
    """Per person category (in the manifest's order; persons without one under "(none)", last): persons;
    looking (those who should be engaged: facing and looking for at least the minimum); engaged (at all);
    recall = looking persons engaged on time / looking persons; false = persons not looking who were
    engaged / persons not looking; precision = engaged persons engaged only while facing / engaged persons.
    Engagements of tracks on no listed person belong to no category (only the overall precision counts
    them). A figure without cases is None."""
    groups: dict[str, list[dict[str, Any]]] = {}
    for r in results:
        for p in r["persons"]:
            groups.setdefault(p.get("category") or NO_CATEGORY, []).append(p)
    if NO_CATEGORY in groups:  # last, whatever the order of the manifest
        groups[NO_CATEGORY] = groups.pop(NO_CATEGORY)
    out = {}
    for c, ps in groups.items():
        looking = [p for p in ps if p["should_engage"]]
        others = [p for p in ps if not p["should_engage"]]
        engaged = [p for p in ps if p["engaged_s"] is not None]
        on_time = sum(p["on_time"] for p in looking)
        false = sum(p["engaged_s"] is not None for p in others)
        right = sum(p["wrong_engagements"] == 0 for p in engaged)
        out[c] = {
            "persons": len(ps),
            "looking": len(looking),
            "engaged": len(engaged),
            "engaged_on_time": on_time,
            "recall": rate(on_time, len(looking)),
            "not_looking": len(others),
            "false_engaged": false,
            "false_rate": rate(false, len(others)),
            "engaged_right": right,
            "precision": rate(right, len(engaged)),
        }
    return out


def format_footage_category_table(categories: dict[str, dict[str, Any]]) -> list[str]:
    """Lines: one row per category, then the whole (recall a/b and its rate, false engagements over the
    persons not looking and its rate, precision)."""

    def row(name: str, v: dict[str, Any]) -> tuple[str, ...]:
        return (
            name,
            str(v["persons"]),
            str(v["looking"]),
            str(v["engaged"]),
            f"{v['engaged_on_time']}/{v['looking']}",
            format_number(v["recall"]),
            f"{v['false_engaged']}/{v['not_looking']}",
            format_number(v["false_rate"]),
            format_number(v["precision"]),
        )

    total: dict[str, Any] = {
        k: sum(v[k] for v in categories.values())
        for k in ("persons", "looking", "engaged", "engaged_on_time", "not_looking", "false_engaged", "engaged_right")
    }
    total.update(
        recall=rate(total["engaged_on_time"], total["looking"]),
        false_rate=rate(total["false_engaged"], total["not_looking"]),
        precision=rate(total["engaged_right"], total["engaged"]),
    )
    return text_table(
        ("category", "persons", "looking", "engaged", "on time", "recall", "false", "false rate", "precision"),
        [*(row(c, v) for c, v in categories.items()), row("all listed persons", total)],
        markdown=False,
    )


def _median_max(values: list[float]) -> tuple[float | None, float | None]:
    return (float(np.median(values)), float(max(values))) if values else (None, None)


def summarise_footage_gestures(results: list[dict[str, Any]]) -> dict[str, Any]:
    """Per gesture class: spans (clear, borderline), answered, recall; events of that label and the share
    that answered a span (precision); delays after the span's start and end (median, max); false gestures
    on items without any span, and in all."""
    spans = [g for r in results for g in r.get("gesture_spans", [])]
    events: dict[str, int] = {}
    for r in results:
        for label in r["gestures"]:
            events[label] = events.get(label, 0) + 1
    classes: dict[str, Any] = {}
    for c in sorted({g["class"] for g in spans} | set(events)):
        mine = [g for g in spans if g["class"] == c]
        clear = [g for g in mine if not g["borderline"]]
        border = [g for g in mine if g["borderline"]]
        answered = [g for g in clear if g["answered"]]
        right_events = sum(1 for g in spans if g["answered"] and g["label"] == c)
        classes[c] = {
            "spans": len(clear),
            "answered": len(answered),
            "recall": rate(len(answered), len(clear)),
            "borderline_spans": len(border),
            "borderline_answered": sum(g["answered"] for g in border),
            "events": events.get(c, 0),
            "precision": rate(right_events, events.get(c, 0)),
            "after_start_s": _median_max([g["after_start_s"] for g in answered]),
            "after_end_s": _median_max([g["after_end_s"] for g in answered]),
        }
    negative = [r for r in results if not r.get("gesture_spans")]
    return {
        "classes": classes,
        "wrong_label": sum(len(r.get("wrong_gestures", [])) for r in results),
        "false": sum(len(r.get("false_gestures", [])) for r in results),
        "false_on_clips_without_gestures": sum(len(r.get("false_gestures", [])) for r in negative),
        "clips_without_gestures": len(negative),
    }


def format_footage_gesture_table(summary: dict[str, Any]) -> list[str]:
    """Lines: one row per gesture class (clear spans; borderline apart), then the wrong and false gestures."""
    rows = []
    for c, v in summary["classes"].items():
        a_s, a_e = v["after_start_s"], v["after_end_s"]
        rows.append(
            (
                c,
                f"{v['answered']}/{v['spans']}",
                format_number(v["recall"]),
                f"{v['borderline_answered']}/{v['borderline_spans']}",
                str(v["events"]),
                format_number(v["precision"]),
                f"{format_number(a_s[0])} / {format_number(a_s[1])}",
                f"{format_number(a_e[0])} / {format_number(a_e[1])}",
            )
        )
    lines = text_table(
        (
            "gesture",
            "answered",
            "recall",
            "borderline",
            "events",
            "precision",
            "after start s med/max",
            "after end s med/max",
        ),
        rows,
        markdown=False,
    )
    lines.append(
        f"gestures with a wrong label inside a span: {summary['wrong_label']}; false gestures {summary['false']} "
        f"({summary['false_on_clips_without_gestures']} on the {summary['clips_without_gestures']} items without "
        "gestures)"
    )
    return lines


def format_footage_table(results: list[dict[str, Any]], summary: dict[str, Any]) -> str:
    """Plain-text table: one row per person, one per item's unlisted engagements and gestures, then the summary."""
    rows = []
    for r in results:
        for p in r["persons"]:
            rows.append(
                (
                    r["source"],
                    p["name"],
                    format_number(p["facing_s"]),
                    "yes" if p["should_engage"] else "no",
                    format_number(p["engaged_s"]),
                    ("yes" if p["on_time"] else "NO") if p["should_engage"] else "-",
                    str(p["wrong_engagements"]),
                    str(p["tracks"]),
                    str(p["id_switches"]),
                )
            )
        if r["unlisted_engagements"] or not r["persons"]:
            rows.append((r["source"], "(anybody else)", "-", "no", "-", "-", str(r["unlisted_engagements"]), "-", "-"))
    lines = text_table(
        ("source", "person", "facing s", "should", "engaged at s", "on time", "wrong", "tracks", "id sw."),
        rows,
        markdown=False,
    )
    gest = {r["source"]: r["gestures"] for r in results if r["gestures"]}
    if summary["gestures"]["classes"]:
        lines.append("")
        lines.extend(format_footage_gesture_table(summary["gestures"]))
    lines.append("")
    lines.append("gesture events: " + (", ".join(f"{s}: {', '.join(g)}" for s, g in gest.items()) if gest else "none"))
    s = summary
    lines.append(
        f"intent recall {s['engaged_on_time']}/{s['should_engage']} persons on time; precision "
        f"{s['precision']:.2f} ({s['engaged']} engaged, {s['wrong_engagements']} wrong engagements); "
        f"id switches {s['id_switches']}; gesture events {s['gesture_events']}"
    )
    cats = s.get("categories", {})
    if any(c != NO_CATEGORY for c in cats):  # a manifest without categories: no such table
        lines.append("")
        lines.append("by category (looking: should be engaged; false: engaged though not looking):")
        lines.extend(format_footage_category_table(cats))
    return "\n".join(lines)
