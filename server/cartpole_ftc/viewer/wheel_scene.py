"""The 3D inertia-wheel pendulum of one tab: a stand, the pendulum hinged on it, and at its
tip the wheel, whose spokes and rim mark turn with φ.

Frames as the cart–pole's (:mod:`cartpole_ftc.viewer.scene`): x to the right, z up, the
camera looking along +y; θ = 0 is the pendulum upright and θ > 0 leans it towards +x, a
rotation by θ about +y. The wheel is a child of the pendulum (``/wheel/pendulum/wheel``)
turned by φ about the same axis, so that its angle in the world is θ + φ, as in the plant
(φ is the wheel's angle relative to the pendulum). One frame of animation is two rotations.
The sizes are drawn, not measured: the plant's fields are inertias and a mass moment, not
lengths, so the kit's pendulum is drawn ARM m from pivot to axle with a wheel WHEEL_RADIUS
m in radius. At the wheel's highest speeds (hundreds of rad/s) it turns by more than a spoke
per frame, so the spokes may seem to stand or turn back, as on film: slow playback shows
the turn.
"""

from __future__ import annotations

import math

from viser import SceneApi

from cartpole_ftc.viewer import writes
from cartpole_ftc.viewer.recording import Pose, Recording
from cartpole_ftc.viewer.scene import FAILED_COLOUR, POLE_COLOUR, pole_wxyz

ARM = 0.22  # m, pivot to the wheel's axle (drawn)
WHEEL_RADIUS = 0.07  # m (drawn)
WHEEL_THICKNESS = 0.012  # m
PIVOT_HEIGHT = 0.30  # m above the floor
WHEEL_DEPTH = -0.03  # m: the wheel sits in front of the rod (towards the camera)
SPOKES = 3  # bars across the wheel: six spokes
WHEEL_COLOUR = (52, 98, 178)
SPOKE_COLOUR = (235, 235, 240)
MARK_COLOUR = (240, 140, 0)  # one spot on the rim: the wheel's angle at a glance
STAND_COLOUR = (70, 70, 80)
# Camera (position, look-at) in m: the whole pendulum with room to lean either way; on a
# phone pulled back and tilted, as the cart–pole's is, to clear viser's control sheet.
WHEEL_DESKTOP_CAMERA = ((0.0, -0.9, 0.42), (0.0, 0.0, 0.32))
WHEEL_PHONE_CAMERA = ((0.0, -1.9, 0.4), (0.0, 0.0, -0.35))


def axle_along_y() -> tuple[float, float, float, float]:
    """The quaternion that lays a cylinder's axis (+z) along −y: a disc facing the camera."""
    return (math.cos(math.pi / 4), math.sin(math.pi / 4), 0.0, 0.0)


def spoke_turn(index: int) -> tuple[float, float, float, float]:
    """The turn about y (the axle) of the spoke bar ``index``, evenly around the wheel."""
    return pole_wxyz(index * math.pi / SPOKES)


def tip(pose: Pose) -> tuple[float, float, float]:
    """Where the wheel's axle is at ``pose`` (m, world frame)."""
    return (ARM * math.sin(pose.theta), WHEEL_DEPTH, PIVOT_HEIGHT + ARM * math.cos(pose.theta))


class WheelScene:
    """The scene nodes of one tab's inertia-wheel pendulum, created once and hidden until
    the tab shows the wheel; :meth:`show` turns them."""

    def __init__(self, scene: SceneApi) -> None:
        self.scene = scene
        self.root = scene.add_frame("/wheel", show_axes=False, visible=False)
        scene.add_box(
            "/wheel/base",
            color=STAND_COLOUR,
            dimensions=(0.24, 0.14, 0.03),
            position=(0, 0.04, 0.015),
        )
        scene.add_box(
            "/wheel/post",
            color=STAND_COLOUR,
            dimensions=(0.03, 0.03, PIVOT_HEIGHT),
            position=(0.0, 0.04, PIVOT_HEIGHT / 2),
        )
        scene.add_grid("/wheel/floor", width=1.2, height=1.2, cell_size=0.1)
        scene.add_icosphere(
            "/wheel/pivot", radius=0.016, color=(60, 60, 60), position=(0, 0, PIVOT_HEIGHT)
        )
        self.pendulum = scene.add_frame(
            "/wheel/pendulum", show_axes=False, position=(0.0, 0.0, PIVOT_HEIGHT)
        )
        self.rod = scene.add_box(
            "/wheel/pendulum/rod",
            color=POLE_COLOUR,
            dimensions=(0.02, 0.012, ARM),
            position=(0.0, 0.0, ARM / 2),
        )
        self.wheel = scene.add_frame(
            "/wheel/pendulum/wheel", show_axes=False, position=(0.0, WHEEL_DEPTH, ARM)
        )
        self.disc = scene.add_cylinder(
            "/wheel/pendulum/wheel/disc",
            radius=WHEEL_RADIUS,
            height=WHEEL_THICKNESS,
            color=WHEEL_COLOUR,
            wxyz=axle_along_y(),
        )
        for i in range(SPOKES):
            scene.add_frame(f"/wheel/pendulum/wheel/spoke{i}", show_axes=False, wxyz=spoke_turn(i))
            scene.add_box(
                f"/wheel/pendulum/wheel/spoke{i}/bar",
                color=SPOKE_COLOUR,
                dimensions=(0.008, 0.004, 2 * WHEEL_RADIUS * 0.92),
                position=(0.0, -WHEEL_THICKNESS / 2 - 0.002, 0.0),
            )
        scene.add_icosphere(
            "/wheel/pendulum/wheel/mark",
            radius=0.011,
            color=MARK_COLOUR,
            position=(0.0, -WHEEL_THICKNESS / 2 - 0.004, WHEEL_RADIUS * 0.8),
        )
        self.clock = scene.add_label(
            "/wheel/time",
            "t = 0.00 s",
            position=(0.0, 0.0, PIVOT_HEIGHT + ARM + WHEEL_RADIUS + 0.12),
            anchor="bottom-center",
        )
        self.failure_label = scene.add_label(
            "/wheel/failure", "", position=(0.0, 0.0, 0.0), anchor="bottom-center", visible=False
        )
        self.failed = False

    def set_visible(self, shown: bool) -> None:
        """Show the wheel (the tab shows this system) or hide it."""
        if self.root.visible != shown:
            self.root.visible = shown

    def load(self, recording: Recording) -> None:
        """Fit the scene to a run: no failure shown, its first pose."""
        self.show_failure(None)
        self.show(recording.pose(0.0))

    def show_failure(self, pose: Pose | None, text: str = "") -> None:
        """Mark where a run failed: pendulum and wheel turn red and ``text`` stands over the
        wheel at the last pose; None takes the cue away."""
        failed = pose is not None
        if failed == self.failed:
            return
        self.failed = failed
        self.rod.color = FAILED_COLOUR if failed else POLE_COLOUR
        self.disc.color = FAILED_COLOUR if failed else WHEEL_COLOUR
        if pose is not None:
            x, y, z = tip(pose)
            self.failure_label.position = (x, y, z + WHEEL_RADIUS + 0.03)
            self.failure_label.text = text
        self.failure_label.visible = failed

    def show_hit(self, side: int) -> None:
        """The cart's end stops: the wheel has none."""

    def show(self, pose: Pose) -> None:
        """Turn the pendulum to θ and the wheel to φ on it; call inside the client's
        ``atomic()`` (written with :mod:`~cartpole_ftc.viewer.writes`, every frame)."""
        writes.turn(self.pendulum, pole_wxyz(pose.theta))
        writes.turn(self.wheel, pole_wxyz(pose.phi))
        writes.text(self.clock, f"t = {pose.t:.2f} s")

    def legend(self) -> str:
        """What the view's marks mean, under the charts."""
        return (
            "The wheel's spokes and orange mark turn with φ, its angle on the pendulum; "
            "the torque τ is on the charts."
        )
