"""PNG figures of a gesture evaluation (needs the ``plots`` extra: matplotlib).

* ``confusion_<perturbation>.png``: counts like thesis Fig. 5.11, rows the
  true gesture ("none": an event matching no repetition), columns the
  reported one ("missed": no event);
* ``timeline_<perturbation>.png``: per tested recording (or block), the
  repetitions as grey bars and each event as a bar from its start to its end,
  coloured by label, with a tick where it was reported (the first run of a
  repeated random perturbation);
* ``repetitions.png``: the kinematic signal each recording's repetitions were
  located on, with the located repetitions shaded, to check them by eye.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .labels import GESTURE_NAMES
from .repetitions import CORE_SW, REST_SW, repetition_signal

__all__ = ["PLOTS_EXTRA_MISSING", "write_plots"]

PLOTS_EXTRA_MISSING = "plots need matplotlib: pip install 'hri_intent[plots]'"
COLOURS = dict(
    zip((*GESTURE_NAMES, "none"), ("tab:blue", "tab:cyan", "tab:red", "tab:orange", "tab:green", "tab:purple", "grey"))
)


def _pyplot():
    try:
        import matplotlib
    except ImportError:
        raise ImportError(PLOTS_EXTRA_MISSING) from None
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _safe(name: str) -> str:
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in name)


def confusion_png(summary: dict, title: str, path: Path) -> None:
    plt = _pyplot()
    c = summary["confusion"]
    counts = np.asarray(c["counts"])
    keep_r = [i for i in range(len(c["rows"])) if counts[i].sum() or c["rows"][i] == "none"]
    keep_c = [
        j
        for j in range(len(c["columns"]))
        if counts[:, j].sum() or c["columns"][j] == "missed" or c["columns"][j] in [c["rows"][i] for i in keep_r]
    ]
    m = counts[np.ix_(keep_r, keep_c)]
    fig, ax = plt.subplots(figsize=(max(5.0, 1.6 + 0.9 * len(keep_c)), 1.4 + 0.6 * len(keep_r)))
    rows = m.sum(axis=1, keepdims=True)
    ax.imshow(np.where(rows > 0, m / np.maximum(rows, 1), 0), cmap="Blues", vmin=0, vmax=1)
    for i in range(m.shape[0]):
        for j in range(m.shape[1]):
            ax.text(
                j,
                i,
                str(m[i, j]),
                ha="center",
                va="center",
                color="white" if rows[i, 0] and m[i, j] / rows[i, 0] > 0.6 else "black",
            )
    ax.set_xticks(range(len(keep_c)), [c["columns"][j] for j in keep_c], rotation=30, ha="right")
    ax.set_yticks(range(len(keep_r)), [c["rows"][i] for i in keep_r])
    ax.set_xlabel("reported")
    ax.set_ylabel("true")
    ax.set_title(title.replace(", ", "\n", 1), fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def timeline_png(folds: list[dict], title: str, path: Path) -> None:
    plt = _pyplot()
    fig, axes = plt.subplots(len(folds), 1, figsize=(11, 0.55 * len(folds) + 1.0), squeeze=False)
    for ax, f in zip(axes[:, 0], folds):
        for r in f["repetitions"]:
            ax.barh(1, r["end_s"] - r["start_s"], left=r["start_s"], height=0.6, color="lightgrey", edgecolor="grey")
        for e in f["events"]:
            ax.barh(0, e["end_s"] - e["start_s"], left=e["start_s"], height=0.6, color=COLOURS.get(e["label"], "black"))
            ax.plot([e["emitted_s"]] * 2, [-0.4, 0.4], color="black", lw=1)
        ax.set_xlim(*f["span_s"])
        ax.set_ylim(-0.6, 1.6)
        ax.set_yticks([0, 1], ["events", "reps"], fontsize=7)
        ax.tick_params(axis="x", labelsize=7)
        ax.set_title(f["tested"], fontsize=7, loc="left", pad=2)
    handles = [plt.Rectangle((0, 0), 1, 1, color=c) for c in COLOURS.values()]
    fig.suptitle(
        title + "; time (s); grey: repetitions, coloured: events, black tick: when reported",
        fontsize=9,
        x=0.01,
        ha="left",
    )
    fig.tight_layout(rect=(0, 0.03, 1, 0.98))
    fig.legend(handles, list(COLOURS), loc="lower right", fontsize=7, ncol=7, frameon=False)
    fig.savefig(path, dpi=100)
    plt.close(fig)


def repetitions_png(recs, path: Path) -> None:
    plt = _pyplot()
    fig, axes = plt.subplots(len(recs), 1, figsize=(11, 1.1 * len(recs) + 0.6), squeeze=False)
    for ax, r in zip(axes[:, 0], recs):
        sig = repetition_signal(r.time_s, r.joints, r.label)
        ax.plot(r.time_s, sig, lw=0.8, color="black")
        for p in r.repetitions:
            ax.axvspan(p.start_s, p.end_s, color=COLOURS.get(r.label, "grey"), alpha=0.25)
            ax.axvline(p.recognisable_s, color=COLOURS.get(r.label, "grey"), lw=0.8, ls="--")
        ax.axhline(CORE_SW, color="grey", lw=0.5, ls=":")
        ax.axhline(REST_SW, color="grey", lw=0.5, ls=":")
        ax.set_xlim(r.time_s[0], r.time_s[-1])
        ax.tick_params(labelsize=7)
        ax.set_title(
            f"{r.key}: {len(r.repetitions)} {r.label} "
            f"({'located' if r.located else 'annotated'}; dashed: recognisable)",
            fontsize=7,
            loc="left",
            pad=2,
        )
    fig.supylabel("departure from rest (shoulder widths)", fontsize=8)
    fig.supxlabel("time (s)", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def write_plots(report: dict, recs, folder: str | Path) -> list[Path]:
    """Every figure of a report into ``folder``; the paths written."""
    _pyplot()
    out_dir = Path(folder)
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    if recs:
        repetitions_png(recs, out_dir / "repetitions.png")
        written.append(out_dir / "repetitions.png")
    for name, res in report.get("perturbations", {}).items():
        title = f"{report['mode']} mode, perturbation {name}" + (
            ", leave-one-recording-out" if report["leave_one_recording_out"] else ""
        )
        p = out_dir / f"confusion_{_safe(name)}.png"
        confusion_png(res, title, p)
        written.append(p)
        p = out_dir / f"timeline_{_safe(name)}.png"
        runs = res.get("runs", 1)
        timeline_png(res["folds"][: len(res["folds"]) // runs], title + (f", run 1 of {runs}" if runs > 1 else ""), p)
        written.append(p)
    return written
