"""The REST and websocket routes, each a thin router under ``/api``."""
