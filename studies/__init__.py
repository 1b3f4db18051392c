"""One-off studies: each folder holds its script (``study.py``), its JSON and its page.

Not part of the installed packages; run from the repository root, for example
``python -m studies.tune_robust.study --out studies/tune_robust/tuning.json``.
"""
