"""Training (needs the ``train`` extra: scikit-learn, hmmlearn); never imported at run time.

``thesis_data``: the thesis folder as feature tables; ``model_selection``: the
thesis grids and Bayes thresholds; ``intent``: the potential-intent models;
``gestures`` and ``segment_annotation``: the segment classifier and the HMM
bank; ``export``: fitted models as the bundle's JSON.
"""
