"""The reference run's ghost: a translucent cart–pole that plays the reference in step.

It hangs from ``/track`` beside the real cart, so it slides with the rail when the view
follows the cart, and it is hidden while the tab has no reference. Same frame and pose
conventions as :mod:`cartpole_ftc.viewer.scene`.
"""

from __future__ import annotations

from viser import SceneApi

from cartpole_ftc.viewer.plots import REFERENCE_LABEL
from cartpole_ftc.viewer.recording import Pose
from cartpole_ftc.viewer.scene import BODY, BODY_CENTRE, PIVOT, pole_wxyz

GHOST_COLOUR = (134, 142, 150)
GHOST_OPACITY = 0.35
GHOST_DEPTH = 0.32  # m behind the real cart (+y, away from the camera)


class Ghost:
    """The ghost's nodes, created once and hidden; :meth:`show` moves them."""

    def __init__(self, scene: SceneApi) -> None:
        look = {"color": GHOST_COLOUR, "opacity": GHOST_OPACITY, "cast_shadow": False}
        self.cart = scene.add_frame(
            "/track/ghost", show_axes=False, position=(0, GHOST_DEPTH, 0), visible=False
        )
        scene.add_box(
            "/track/ghost/body", dimensions=BODY, position=(0.0, 0.0, BODY_CENTRE), **look
        )
        self.pole = scene.add_frame("/track/ghost/pole", show_axes=False, position=(0, 0, PIVOT))
        self.rod = scene.add_cylinder("/track/ghost/pole/rod", radius=0.012, height=0.5, **look)
        self.bob = scene.add_icosphere("/track/ghost/pole/bob", radius=0.04, **look)
        self.label = scene.add_label(
            "/track/ghost/label", REFERENCE_LABEL, position=(0.0, 0.0, BODY_CENTRE + 0.16)
        )
        self.length = 0.0
        self.set_pole_length(0.5)

    def set_pole_length(self, length: float) -> None:
        """Draw the reference's pole ``length`` m long."""
        if length != self.length:
            self.length = length
            self.rod.height = length
            self.rod.position = (0.0, 0.0, length / 2)
            self.bob.position = (0.0, 0.0, length)

    def show(self, pose: Pose | None) -> None:
        """Put the ghost at ``pose``, or hide it (None); call inside ``atomic()``."""
        if pose is None:
            if self.cart.visible:
                self.cart.visible = False
            return
        self.cart.position = (pose.x, GHOST_DEPTH, 0.0)
        self.pole.wxyz = pole_wxyz(pose.theta)
        if not self.cart.visible:
            self.cart.visible = True
