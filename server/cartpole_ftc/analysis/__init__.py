"""Analyses over the simulation core: the gain check, the tuner, maps and Monte Carlo.

Each is a plain function of a validated request, callable from Python, the CLI, REST and the
page alike; multi-run work goes through an :class:`~cartpole_ftc.executors.Executor`.
"""
