"""Operational-space dynamic performance of robot arms (Khatib & Burdick 1986).

Load an arm (``preset``, ``load`` for a design file or a URDF, ``from_json``), then
``arm.analyze(q)`` for one configuration, ``arm.figures(Q)`` for many at once on every
core, ``arm.map()`` over two joints, ``arm.summary()`` for the workspace averages,
``optimize(arm)`` for the design study, ``choose_drives(arm, mass_budget)`` for motors
and gears from a catalogue. Every error is a ``ValueError`` whose
message names the field, joint or link at fault, as the ``opspace`` command line does.
"""

from ._opspace import (
    DEFAULT_SAMPLES,
    Analysis,
    Arm,
    choose_drives,
    from_json,
    load,
    load_design,
    optimize,
    preset,
    preset_names,
    sweep,
)

__all__ = [
    "DEFAULT_SAMPLES",
    "Analysis",
    "Arm",
    "choose_drives",
    "from_json",
    "load",
    "load_design",
    "optimize",
    "preset",
    "preset_names",
    "sweep",
]
