"""Analyses over the simulation core: the gain check, the tuner, maps and Monte Carlo.

Each is a function of a validated request or spec, callable from Python, the CLI, the REST
API and the page alike; multi-run work goes through an :class:`~cartpole_ftc.executors.Executor`.
"""
