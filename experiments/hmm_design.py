"""The HMM design comparison of the README ("HMM design"): each design's
HMMs fitted on the thesis sequence files, then the detector end to end:
leave-one-recording-out on the thesis recordings (6 perturbations, 2 runs of
the random ones), synthetic gestures, synthetic scenes (seeds + 2..3) and
continuing waves. Needs the train extra.

    python experiments/hmm_design.py [VARIANT_INDEX ...]
"""

from __future__ import annotations

import copy
import json
import sys
import tempfile
from pathlib import Path

from hri_intent.bundle import load_bundle
from hri_intent.evaluation import perturb
from hri_intent.evaluation.gestures import evaluate_recordings
from hri_intent.evaluation.labels import load_labelled
from hri_intent.evaluation.synthetic_sets import synthetic_long_waves, synthetic_negatives, synthetic_recordings
from hri_intent.io.feature_tables import bundled_feature_tables_path, load_feature_tables
from hri_intent.training.export import hmm_to_json
from hri_intent.training.gestures import GESTURES, NO_GESTURE, _unpack, fit_hmm

THESIS = Path(__file__).resolve().parents[1] / "data" / "thesis"
# (name, hidden states, collapse immediate repeats, end symbol)
VARIANTS = [
    ("collapse + end symbol, 11 states (shipped)", 11, True, True),
    ("no collapse + end symbol, 11", 11, False, True),
    ("no collapse, no end symbol (thesis), 11", 11, False, False),
    ("collapse, no end symbol, 11", 11, True, False),
    ("collapse + end symbol, 6", 6, True, True),
    ("collapse + end symbol, 3", 3, True, True),
    ("no collapse + end symbol, 6", 6, False, True),
]


def totals(report: dict) -> str:
    out = []
    for p, r in report["perturbations"].items():
        per = r["per_gesture"].values()
        out.append(
            f"{p}: {sum(m['right'] for m in per)}/{sum(m['repetitions'] for m in per)} "
            f"({sum(r['confusion']['counts'][-1])} false)"
        )
    return "; ".join(out)


def main() -> None:
    chosen = [VARIANTS[int(i)] for i in sys.argv[1:]] or VARIANTS
    recs = load_labelled([THESIS / d for d in ("hi_rigth_gesture", "handshake_rigth_gesture", "bow_gesture")], None)
    perts = [
        perturb.parse_perturbation(s) for s in ("none", "fps=30", "jitter=3", "missing=0.1", "mirror", "crop=hips")
    ]
    tables = load_feature_tables(bundled_feature_tables_path())
    seqs = {n: _unpack(tables[f"hmm_seq_{n}"]) for n in (*GESTURES, NO_GESTURE)}
    raw = load_bundle(None)["raw"]
    for name, states, collapse, end in chosen:
        bundle = copy.deepcopy(raw)
        g = bundle["models"]["gestures"]
        for n, ss in seqs.items():
            g["hmm"][n] = {
                **g["hmm"][n],
                **hmm_to_json(fit_hmm(ss, seed=0, n_states=states, collapse=collapse, end=end)),
            }
        g["collapse_repeats"] = collapse
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "bundle.json"
            path.write_text(json.dumps(bundle), encoding="utf-8")
            real = evaluate_recordings(recs, perts, bundle_path=path, repeats=2)
            syn = evaluate_recordings(synthetic_recordings(), perts, bundle_path=path)
            neg = synthetic_negatives(seeds=(2, 3), bundle_path=path)
            waves = synthetic_long_waves(bundle_path=path)
        print(f"== {name}")
        print("  thesis recordings:", totals(real))
        print("  synthetic gestures:", totals(syn))
        print(
            "  scenes, false gestures:",
            {k: v["false_gestures"] for k, v in neg.items() if v["false_gestures"]},
            "total",
            sum(v["false_gestures"] for v in neg.values()),
            f"in {sum(v['minutes'] for v in neg.values()):.0f} min",
        )
        print(
            "  continuing waves (recall, precision, s after the second swing):",
            {
                k: (m["recall"], m["precision"], m["latency_recognisable_s_median"])
                for k, m in waves["per_gesture"].items()
                if m["repetitions"]
            },
            flush=True,
        )


if __name__ == "__main__":
    main()
