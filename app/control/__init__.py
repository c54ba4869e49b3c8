"""Live control (THESIS §6): a calibrated glove frame → rig motion. No Qt: the studio's worker
and the headless ``perform`` command run the same :class:`app.control.performance.Performance`.
"""
