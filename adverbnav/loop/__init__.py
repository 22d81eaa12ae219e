"""The closed loop in the simulator: where the navigator and the world meet.

runner.py   one run: Sim observation -> Navigator.step -> Sim.step, written to a run folder
plots.py    top view, speed plot and video from a run's recorded rows
study.py    the reference's two closed-loop studies as seeded sweeps (``adverbnav.parallel``)
"""
