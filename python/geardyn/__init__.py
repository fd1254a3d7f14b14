"""GearDyn's Python side: diagnostics on plain signals, the paper's studies, and the test rig.

- geardyn.diagnostics: synchronous average and condition indicators (docs/model.md §9);
- geardyn.paths: where the built FMUs are;
- geardyn.rig: the paper's test rig as a co-simulation of Motor, GearDyn and Brake.
"""
__version__ = "0.2.0"
