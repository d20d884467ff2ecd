"""The browser experience: viser's 3D page, served and relayed on the app's one port.

``router`` serves viser's client at ``/``, relays its websocket on ``/`` to a viser server
on loopback, and serves the pages of ``web/`` (``/about``, the guides at ``/guide/``,
``/web/…``); include it last.
``lifespan`` starts that viser server and builds each tab's private
:class:`~cartpole_ftc.viewer.session.Session`.
"""

from fastapi import APIRouter

from cartpole_ftc.viewer import guide_routes, pages, relay
from cartpole_ftc.viewer.lifespan import lifespan

router = APIRouter()
router.include_router(pages.router)
router.include_router(guide_routes.router)
router.include_router(relay.router)

__all__ = ["lifespan", "router"]
