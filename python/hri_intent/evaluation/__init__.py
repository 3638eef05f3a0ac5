"""Evaluation: how well the detectors do on labelled data (offline tooling; never imported at run time).

The gesture evaluation (``hri-intent evaluate``): ``gestures`` runs it over
labelled recordings, leave-one-recording-out, under perturbations; ``labels``
reads the ground truth and ``repetitions`` locates repetitions from the
kinematics; ``folds`` refits the segment classifier per held-out recording;
``matching`` pairs the detector's events with the repetitions;
``synthetic_sets`` holds the synthetic test sets; ``plots`` the figures.
``synth`` generates synthetic BODY_25 motion, ``perturb`` perturbs BODY_25
sequences. The live system on footage with ground truth
(``hri-intent evaluate-footage``): ``footage``. ``tables``: the summaries and
text tables of both.
"""
