"""The cross-checks of pddo against external solvers, one module each, all ending in the report
of ``pddo.checks.report`` (report.json, report.md, exit status 0 agreement, 1 not, 2 invalid
input, 3 a solver failed):

- ``heat``: FiPy and scikit-fem on heat-conduction scenes (``python -m pddo.checks
  heat|fipy|skfem SCENE``, what ``pddo crosscheck heat|fipy|skfem`` runs);
- ``openfoam``: interFoam on two-fluid flow scenes (``python -m pddo.checks openfoam SCENE``,
  what ``pddo crosscheck openfoam`` runs), which hands the scenes with ``[effects.wetting]`` to
- ``wetting``: the sessile drops against interFoam (``python -m pddo.checks.wetting``);
- ``thermo``: one interThermocapillaryFoam run of a heat + Marangoni scene
  (``python -m pddo.checks.thermo``);
- ``migration``: the thermo-capillary migration against interThermocapillaryFoam
  (``python -m pddo.checks.migration``).

They build on the models and writers of ``pddo`` (``pddo.heat``, ``pddo.fipy``, ``pddo.skfem``,
``pddo.openfoam``, ``pddo.foamrun``, ...) and the bindings; nothing outside this package imports
it. ``scripts/import_cycles.py`` checks that there are no import circles.
"""
