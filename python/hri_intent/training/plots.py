"""The thesis's figures from a training report (``hri-intent train --plots DIR``).

Everything is drawn from the report JSON alone (matplotlib, the ``plots``
extra, non-interactive Agg backend), so a saved report can be re-plotted:

* ``cv_grid_head_pose.png``, ``cv_grid_posture.png``, ``cv_grid_segments.png``:
  5-fold CV accuracy over the thesis grid per modality (thesis Fig. 5.4-5.10):
  SVC C x gamma as a heat map (mean and +- std over the folds per cell), KNN
  accuracy against k with the fold std as error bars; the chosen model marked;
* ``gaze_threshold.png``, ``intent_threshold.png``: the per-class histograms
  the Bayes-risk thresholds are chosen on, with the thresholds (Fig. 5.3 / 5.8);
* ``confusion_segments.png``, ``confusion_hmm.png``: cross-validated confusion
  matrices of the segment classifiers and of the HMM bank (Fig. 5.11).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["write_plots", "FIGURES"]

FIGURES = (
    "cv_grid_head_pose.png",
    "cv_grid_posture.png",
    "cv_grid_segments.png",
    "gaze_threshold.png",
    "intent_threshold.png",
    "confusion_segments.png",
    "confusion_hmm.png",
)
SEGMENT_NAMES = {  # thesis Table 5.1 as segment_annotation reads it (R / L: the subject's right / left arm)
    0: "0 other",
    1: "1 raise R arm",
    2: "2 raise L arm",
    3: "3 (unused)",
    4: "4 R forearm, phi>0",
    5: "5 R forearm, phi<0",
    6: "6 L forearm, phi>0",
    7: "7 L forearm, phi<0",
    8: "8 hands to chest",
    9: "9 trunk down",
    10: "10 trunk up",
}


def _plt():
    import matplotlib

    matplotlib.use("Agg")  # files only, no window
    import matplotlib.pyplot as plt

    return plt


def _chosen_text(chosen: dict[str, Any]) -> str:
    return f"SVC C={chosen['C']:g}, gamma={chosen['gamma']:g}" if chosen["model"] == "svc" else f"KNN k={chosen['k']}"


def _grid_row(fig, axes, part: dict[str, Any], title: str) -> None:
    """One selection (a report part with table / chosen): SVC heat map, KNN curve."""
    from matplotlib.patches import Rectangle

    svc = {(r["C"], r["gamma"]): r for r in part["table"] if r["model"] == "svc"}
    knn = {r["k"]: r for r in part["table"] if r["model"] == "knn"}
    Cs, gammas = sorted({C for C, _ in svc}), sorted({g for _, g in svc})  # the thesis grid, or a selection's own
    mean = np.array([[svc[(C, g)]["cv_accuracy"] for g in gammas] for C in Cs])
    std = np.array([[svc[(C, g)].get("cv_accuracy_std", np.nan) for g in gammas] for C in Cs])
    lo = min(mean.min(), min(r["cv_accuracy"] for r in knn.values()))
    ax = axes[0]
    im = ax.imshow(mean, cmap="viridis", vmin=lo, vmax=1.0, origin="lower")
    for i in range(len(Cs)):
        for j in range(len(gammas)):
            light = mean[i, j] < lo + 0.6 * (1.0 - lo)
            ax.text(
                j,
                i,
                f"{mean[i, j]:.3f}\n±{std[i, j]:.3f}",
                ha="center",
                va="center",
                fontsize=7,
                color="white" if light else "black",
            )
    ax.set_xticks(range(len(gammas)), [f"{g:g}" for g in gammas])
    ax.set_yticks(range(len(Cs)), [f"{C:g}" for C in Cs])
    ax.set_xlabel("gamma")
    ax.set_ylabel("C")
    ax.set_title(f"{title}: SVC (RBF), mean ± std over 5 folds", fontsize=9)
    fig.colorbar(im, ax=ax, fraction=0.046, pad=0.04, label="CV accuracy")
    chosen = part["chosen"]
    if chosen["model"] == "svc":
        i, j = Cs.index(chosen["C"]), gammas.index(chosen["gamma"])
        ax.add_patch(Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, edgecolor="red", linewidth=2.5))
    ax = axes[1]
    ks = sorted(knn)
    ax.errorbar(
        ks,
        [knn[k]["cv_accuracy"] for k in ks],
        yerr=[knn[k].get("cv_accuracy_std", 0.0) for k in ks],
        marker="o",
        capsize=3,
        label="KNN, mean ± std over 5 folds",
    )
    best_svc = mean.max()
    ax.axhline(best_svc, color="grey", linestyle="--", linewidth=1, label=f"best SVC {best_svc:.3f}")
    if chosen["model"] == "knn":
        ax.plot(
            [chosen["k"]],
            [knn[chosen["k"]]["cv_accuracy"]],
            "o",
            markersize=12,
            markerfacecolor="none",
            markeredgecolor="red",
            markeredgewidth=2,
        )
    ax.set_xticks(ks)
    ax.set_xlabel("k (neighbours)")
    ax.set_ylabel("CV accuracy")
    ax.set_title(f"{title}: KNN; chosen {_chosen_text(chosen)} ({part['cv_accuracy']:.3f})", fontsize=9)
    ax.legend(fontsize=7, loc="lower right")
    ax.grid(alpha=0.3)


def _grid_figure(plt, parts: list[tuple[str, dict[str, Any]]], suptitle: str, path: Path) -> Path:
    fig, axes = plt.subplots(
        len(parts), 2, figsize=(11, 4.4 * len(parts)), squeeze=False, gridspec_kw={"width_ratios": [1.1, 1]}
    )
    for row, (title, part) in zip(axes, parts):
        _grid_row(fig, row, part, title)
    fig.suptitle(suptitle, fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=90, bbox_inches="tight")
    plt.close(fig)
    return path


def _histogram_figure(
    plt, part: dict[str, Any], threshold: float, strict: float, xlabel: str, title: str, path: Path
) -> Path:
    h = part["histogram"]
    edges = np.asarray(h["edges"])
    pos, neg = np.asarray(h["positive"], float), np.asarray(h["negative"], float)
    width = np.diff(edges)
    fig, ax = plt.subplots(figsize=(8, 4.2))
    ax.bar(
        edges[:-1],
        pos / pos.sum(),
        width=width,
        align="edge",
        alpha=0.6,
        label=f"{h['positive_name']} (n={int(pos.sum())})",
    )
    ax.bar(
        edges[:-1],
        neg / neg.sum(),
        width=width,
        align="edge",
        alpha=0.6,
        label=f"{h['negative_name']} (n={int(neg.sum())})",
    )
    ax.axvline(
        threshold, color="red", linewidth=2, label=f"Bayes threshold {threshold:.2f} (error {part['min_error']:.3f})"
    )
    if strict != threshold:
        ax.axvline(strict, color="red", linestyle=":", linewidth=1.5, label=f"strict-rule threshold {strict:.2f}")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("fraction of the class's samples per bin")
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=90, bbox_inches="tight")
    plt.close(fig)
    return path


def _confusion(fig, ax, conf: dict[str, Any], names: list[str], title: str) -> None:
    m = np.asarray(conf["matrix"], float)
    rows = m.sum(axis=1, keepdims=True)
    frac = np.divide(m, rows, out=np.zeros_like(m), where=rows > 0)  # each true class sums to 1
    im = ax.imshow(frac, cmap="Blues", vmin=0, vmax=1)
    for i in range(len(m)):
        for j in range(len(m)):
            if m[i, j]:
                ax.text(
                    j,
                    i,
                    f"{int(m[i, j])}",
                    ha="center",
                    va="center",
                    fontsize=7,
                    color="white" if frac[i, j] > 0.5 else "black",
                )
    ax.set_xticks(range(len(names)), names, rotation=45, ha="right", fontsize=7)
    ax.set_yticks(range(len(names)), names, fontsize=7)
    ax.set_xlabel("predicted")
    ax.set_ylabel("true")
    ax.set_title(title, fontsize=9)
    fig.colorbar(im, ax=ax, fraction=0.046, pad=0.04, label="fraction of the true class")


def write_plots(report: dict[str, Any], out_dir: str | Path) -> list[Path]:
    """Write :data:`FIGURES` into ``out_dir`` (created); returns their paths."""
    plt = _plt()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    h, p, s = report["head_pose"], report["posture"], report["segments"]
    paths = [
        _grid_figure(
            plt,
            [("head pose, thesis Euler angles", h["thesis_euler"]), ("head pose, face direction", h["face_direction"])],
            f"Head pose (session {h['session']}, {h['n_samples']} frames): 5-fold CV accuracy",
            out / "cv_grid_head_pose.png",
        ),
        _grid_figure(
            plt,
            [
                ("posture, shoulder width (px)", p["shoulder_width_px"]),
                ("posture, shoulder width ratio", p["shoulder_width_ratio"]),
            ],
            f"Posture ({', '.join(p['sessions'])}): 5-fold CV accuracy",
            out / "cv_grid_posture.png",
        ),
        _grid_figure(
            plt,
            [("segments, published angles", s), ("segments, geometric angles", s["geometric"])],
            f"Gesture segments ({s['n_segments']} published, {s['geometric']['n_segments']} geometric): "
            "5-fold CV accuracy",
            out / "cv_grid_segments.png",
        ),
        _histogram_figure(
            plt,
            report["gaze"],
            report["gaze"]["threshold_m"],
            report["gaze"]["threshold_m_strict_rule"],
            "distance of the gaze point on the robot plane from the camera (m, clipped at 1)",
            f"Gaze (session {report['gaze']['session']}): looking if distance <= threshold; "
            f"accuracy {report['gaze']['accuracy']:.3f}",
            out / "gaze_threshold.png",
        ),
        _histogram_figure(
            plt,
            report["intent"],
            report["intent"]["threshold"],
            report["intent"]["threshold_strict_rule"],
            "fused score 0.47 gaze + 0.38 posture + 0.15 head",
            f"Potential intent (session {report['intent']['session']}): intent if score >= threshold; "
            f"accuracy {report['intent']['accuracy']:.3f}",
            out / "intent_threshold.png",
        ),
    ]
    fig, axes = plt.subplots(1, 2, figsize=(14, 6.2))
    for ax, part, title in (
        (axes[0], s, "published angles (thesis mode)"),
        (axes[1], s["geometric"], "geometric angles (default mode)"),
    ):
        names = [SEGMENT_NAMES.get(int(v), str(v)) for v in part["confusion"]["labels"]]
        _confusion(
            fig,
            ax,
            part["confusion"],
            names,
            f"segments, {title}\n{_chosen_text(part['chosen'])}, 5-fold CV accuracy {part['cv_accuracy']:.3f}",
        )
    fig.suptitle(
        "Segment classifiers: 5-fold cross-validated predictions (counts; colour: fraction of the true class)",
        fontsize=10,
    )
    fig.tight_layout(w_pad=4)
    fig.savefig(out / "confusion_segments.png", dpi=90, bbox_inches="tight")
    plt.close(fig)
    paths.append(out / "confusion_segments.png")
    hmm = report["hmm"]
    fig, ax = plt.subplots(figsize=(6.8, 5.8))
    _confusion(
        fig,
        ax,
        hmm["confusion"],
        hmm["confusion"]["labels"],
        f"HMM bank ({hmm['n_states']} hidden states): {hmm['folds']}-fold CV\nover the training sequences, "
        f"accuracy {hmm['cv_accuracy']:.3f}",
    )
    fig.tight_layout()
    fig.savefig(out / "confusion_hmm.png", dpi=90, bbox_inches="tight")
    plt.close(fig)
    paths.append(out / "confusion_hmm.png")
    return paths
