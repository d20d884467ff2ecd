"""The systems the product simulates, each behind one seam.

A system brings its plant (the compiled right-hand side and its energy), its normal form
and the chain's input coefficient, its linearisation (for LQR and the gain check), its
request's parts (plant, model, initial state, rig), its presets and its trajectory columns;
the control laws (:mod:`cartpole_ftc.controllers.api`), the schema's machinery, the analyses
and the jobs are written once over it. :mod:`cartpole_ftc.systems.registry` names them.

This package's own import is light on purpose: the schema imports the systems' request
parts, and the registry imports the loops, which import the schema.
"""
