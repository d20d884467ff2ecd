"""The web service over the simulation core: REST, batch and websocket streaming.

:func:`~cartpole_ftc.service.app.create_app` builds the FastAPI application;
:func:`~cartpole_ftc.service.server.serve` runs it under uvicorn.
"""
