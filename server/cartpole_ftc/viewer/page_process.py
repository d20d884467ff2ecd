"""A page process (see :mod:`cartpole_ftc.viewer.hosts`): ``python -m
cartpole_ftc.viewer.page_process``.

It runs the app's lifespan (worker pool, jobs, the loopback viser server and its tabs),
prints ``viser port <port>`` on its first line, and ends when its standard input closes.
"""

from __future__ import annotations

import asyncio
import os
import sys

from cartpole_ftc.viewer.hosts import PORT_PREFIX


async def serve_page() -> None:
    """A page process: the app's lifespan (pool, jobs, viser, tabs) until stdin closes."""
    from cartpole_ftc.service.app import create_app

    # A page's bulk work is its tabs' maps and tunings: their chunks share this process's
    # workers in turn with the tabs' runs, rather than start a bulk process (~200 MB) for
    # each page process.
    app = create_app(bulk_process=False)
    async with app.router.lifespan_context(app):
        print(f"{PORT_PREFIX}{app.state.viser.get_port()}", flush=True)
        # Nobody reads the pipe from now on: anything printed later must not fill it.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        await asyncio.to_thread(sys.stdin.read)


if __name__ == "__main__":
    from cartpole_ftc.service.server import SWITCH_INTERVAL

    sys.setswitchinterval(SWITCH_INTERVAL)  # as the server's: the tabs' frames share one lock
    asyncio.run(serve_page())
