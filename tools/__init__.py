"""cfddem's Python tools as one package: ``tools.analysis`` (reading logs, dumps and fluid
snapshots, the paper's groups, fracture diagnostics, figures), ``tools.studies`` (the
paper's studies, the accuracy study, the injection runner) and the benchmarks.

Every script also runs directly (``tools/studies/study.py ...``); run as a script, it puts
the repository root on the path itself. From other code, put the repository root on
``PYTHONPATH`` and import, e.g. ``from tools.analysis.scene_log import SceneLog``.
"""
