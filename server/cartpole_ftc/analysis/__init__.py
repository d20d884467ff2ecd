"""Analyses over many runs of the core: each is a function of a spec, callable from Python,
the CLI, the REST API and the page alike."""
