"""The 3D cart–pole of one tab: rail with distance marks, cart, pole, force arrows, time,
and a rig's end stops.

World frame: x along the rail (m), z up, the camera looks along +y. θ = 0 is the pole
upright and θ > 0 leans it towards +x (its point mass sits at x + l·sinθ, height l·cosθ).
The pole is a child of the cart (``/track/cart/pole``), so one frame of animation is the
cart's position and the pole's rotation about y. Everything physical hangs from
``/track``, which slides under a still camera so that the cart stays in view however far
it travels: the distance marks show where it really is. A request whose ``rig`` has a
``track`` gets two end stops on the rail, placed so that the cart's body touches one when its
centre reaches ±half_length; the one the cart hit turns red when the run trips there.

A swing-up (``controller.kind = "swingup"``) starts with the pole hanging, and a pole
hinged on top of the cart would hang through its body and, longer than the pivot is high,
through the floor. For such a run alone the pole swings in front of the cart, as on a lab
rig (the IP02's pendulum hangs on the cart's front face): its hinge sits on an axle
FRONT_PIVOT m before the body, so pole and bob clear the body, wheels, rail and end stops
at every angle, and the floor drops to below the hanging bob, the rail and its stops
standing on it as on a bench. Every other run's scene is as before.
"""

from __future__ import annotations

import math

import numpy as np
from viser import SceneApi

from cartpole_ftc.viewer import swing_up, writes
from cartpole_ftc.viewer.recording import Pose, Recording

BODY = (0.40, 0.24, 0.14)  # cart body, m
WHEEL_RADIUS = 0.04  # m
RAIL_HEIGHT = 0.03  # m, the rail's top is at z = RAIL_HEIGHT
BODY_CENTRE = RAIL_HEIGHT + 2 * WHEEL_RADIUS + BODY[2] / 2  # m
PIVOT = BODY_CENTRE + BODY[2] / 2  # m above the floor
FOLLOW_DEAD_ZONE = 0.9  # m: the view follows once the cart is this far from its centre
LONGEST_ARROW = 1.0  # m, drawn for the run's largest force
MIN_RAIL_HALF_LENGTH = 3.0  # m
MAX_RAIL_HALF_LENGTH = 1000.0  # m

# Camera (position, look-at) in m. On a phone viser's control sheet covers the lower part
# of the screen, so the view is pulled back and tilted to show the cart near the top.
DESKTOP_CAMERA = ((0.0, -2.9, 0.95), (0.0, 0.0, 0.4))
PHONE_CAMERA = ((0.0, -5.2, 0.9), (0.0, 0.0, -1.6))
PHONE_WIDTH = 576  # px: viser's breakpoint for its mobile layout

FORCE_COLOUR = (240, 140, 0)
DISTURBANCE_COLOUR = (112, 72, 232)
CART_COLOUR = (52, 98, 178)
POLE_COLOUR = (214, 150, 40)
FAILED_COLOUR = (230, 20, 20)  # the pole of a run that diverged, at its end
STOP = (0.05, 0.16, 0.14)  # an end stop's block, m
STOP_COLOUR = (70, 70, 80)
SIDES = (-1, 1)  # the stops at −x and +x
POLE_RADIUS, BOB_RADIUS = 0.015, 0.045  # m
# m from the cart's centre plane to a swing-up's pole plane (−y, towards the camera): the
# bob clears the body's front face by 15 mm.
FRONT_PIVOT = BODY[1] / 2 + BOB_RADIUS + 0.015
FLOOR_CLEARANCE = 0.05  # m between a hanging bob and a swing-up's floor


Camera = tuple[tuple[float, float, float], tuple[float, float, float]]  # position, look-at


def camera_pose(
    css_width: int, desktop: Camera = DESKTOP_CAMERA, phone: Camera = PHONE_CAMERA
) -> Camera:
    """Where the camera starts for a window ``css_width`` CSS pixels wide (not device
    pixels: a 390 px phone at device-pixel ratio 3 has a 1170 px canvas): (position,
    look-at), m; ``desktop`` and ``phone`` are the cart–pole's unless a scene has its own."""
    return phone if 0 < css_width < PHONE_WIDTH else desktop


def pole_wxyz(theta: float) -> tuple[float, float, float, float]:
    """The quaternion (w, x, y, z) of a rotation by θ rad about +y: upright at θ = 0."""
    return (math.cos(theta / 2), 0.0, math.sin(theta / 2), 0.0)


def follow(offset: float, x: float, dead_zone: float = FOLLOW_DEAD_ZONE) -> float:
    """The view's new centre (m) so that the cart at ``x`` is within ``dead_zone`` of it."""
    if x - offset > dead_zone:
        return x - dead_zone
    if offset - x > dead_zone:
        return x + dead_zone
    return offset


def rail_half_length(max_excursion: float) -> float:
    """Half the rail's length (m): the cart's largest |x| plus a metre, whole metres, at
    most MAX_RAIL_HALF_LENGTH (a diverging cart may leave it)."""
    wanted = float(math.ceil(min(max_excursion, MAX_RAIL_HALF_LENGTH) + 1.0))
    return min(MAX_RAIL_HALF_LENGTH, max(MIN_RAIL_HALF_LENGTH, wanted))


def mark_spacing(half_length: float) -> float:
    """Metres between two distance marks: 1, 2 or 5 × 10^k, at most 20 marks a side."""
    decade = 10.0 ** math.floor(math.log10(max(half_length / 20.0, 1.0)))
    return next(s * decade for s in (1.0, 2.0, 5.0, 10.0) if half_length / (s * decade) <= 20)


def mark_positions(half_length: float) -> np.ndarray:
    """x of every distance mark (m), symmetric about 0 and including 0."""
    spacing = mark_spacing(half_length)
    count = int(half_length // spacing)
    return spacing * np.arange(-count, count + 1)


def stop_centre(side: int, half_length: float) -> tuple[float, float, float]:
    """Where the end stop on ``side`` (−1, +1) of a ±``half_length`` m track sits (m): its
    inner face half the body's width beyond the limit, where the body meets it."""
    x = side * (half_length + BODY[0] / 2 + STOP[0] / 2)
    return (x, 0.0, RAIL_HEIGHT + STOP[2] / 2)


def pivot_position(swinging: bool) -> tuple[float, float, float]:
    """Where the pole's hinge sits in the cart's frame, m: on top of the body, or for a
    swing-up on an axle in front of it."""
    return (0.0, -FRONT_PIVOT if swinging else 0.0, PIVOT)


def floor_height(pole_length: float, swinging: bool) -> float:
    """The floor's height, m: 0 under the rail, or for a swing-up below the bob of a pole
    ``pole_length`` m long hanging straight down, if that is lower."""
    if not swinging:
        return 0.0
    return min(0.0, PIVOT - pole_length - BOB_RADIUS - FLOOR_CLEARANCE)


def stop_hit(recording: Recording) -> int:
    """The side (−1, +1) of the end stop a run tripped on, 0 if it did not trip on the
    track (no track, not tripped, or tripped by the pole's watchdog)."""
    rig = recording.request.rig
    if recording.run.status != "tripped" or rig is None or rig.track is None:
        return 0
    x = recording.pose(recording.end).x
    return (1 if x > 0 else -1) if abs(x) > rig.track.half_length else 0


def newtons_per_metre(peak: float) -> float:
    """A round arrow scale (N per m of arrow) so that ``peak`` N is at most LONGEST_ARROW."""
    if not math.isfinite(peak) or peak <= 0:
        return 1.0
    needed = peak / LONGEST_ARROW
    decade = 10.0 ** math.floor(math.log10(needed))
    return next(step * decade for step in (1.0, 2.0, 5.0, 10.0) if step * decade >= needed)


def push_arrow(force: float, scale: float, y: float, z: float) -> np.ndarray | None:
    """An arrow (1, 2, 3) that pushes the cart body from behind with ``force`` N.

    Its head touches the side the force pushes from and its length is |force|/``scale`` m;
    None when it would be shorter than a centimetre.
    """
    length = abs(force) / scale
    if length < 0.01:
        return None
    side = -1.0 if force > 0 else 1.0
    head = side * BODY[0] / 2
    tail = head + side * length
    return np.array([[[tail, y, z], [head, y, z]]], dtype=np.float32)


class CartPoleScene:
    """The scene nodes of one tab, created once; :meth:`show` moves them."""

    def __init__(self, scene: SceneApi) -> None:
        self.scene = scene
        self.offset = 0.0
        self.force_scale = 1.0
        self.disturbance_scale = 1.0
        self.track = scene.add_frame("/track", show_axes=False)
        self.rail = scene.add_box(
            "/track/rail", color=(120, 120, 130), dimensions=(1.0, 0.06, RAIL_HEIGHT)
        )
        self.floor = scene.add_grid("/track/floor", width=1.0, height=12.0, cell_size=0.25)
        self.marks: list = []
        self.half_length = 0.0
        self.pole_length = 0.0
        self.cart = scene.add_frame("/track/cart", show_axes=False)
        scene.add_box(
            "/track/cart/body",
            color=CART_COLOUR,
            dimensions=BODY,
            position=(0.0, 0.0, BODY_CENTRE),
        )
        self._add_wheels()
        self.pole = scene.add_frame("/track/cart/pole", show_axes=False, position=(0, 0, PIVOT))
        self.rod = scene.add_cylinder(
            "/track/cart/pole/rod", radius=POLE_RADIUS, height=0.5, color=POLE_COLOUR
        )
        self.bob = scene.add_icosphere("/track/cart/pole/bob", radius=BOB_RADIUS, color=POLE_COLOUR)
        self.pivot = scene.add_icosphere(
            "/track/cart/pivot", radius=0.025, color=(60, 60, 60), position=(0, 0, PIVOT)
        )
        self.axle = scene.add_cylinder(
            "/track/cart/axle",
            radius=0.012,
            height=FRONT_PIVOT - BODY[1] / 2,
            color=(60, 60, 60),
            wxyz=(math.cos(math.pi / 4), math.sin(math.pi / 4), 0.0, 0.0),  # along y
            position=(0.0, -(FRONT_PIVOT + BODY[1] / 2) / 2, PIVOT),
            visible=False,
        )
        self.swinging = False
        self.force = self._add_arrow("/track/cart/force", FORCE_COLOUR)
        self.disturbance = self._add_arrow("/track/cart/disturbance", DISTURBANCE_COLOUR)
        self.clock = scene.add_label(
            "/time", "t = 0.00 s", position=(0.0, 0.0, 1.45), anchor="bottom-center"
        )
        self.failure = scene.add_icosphere(
            "/track/failure", radius=0.07, color=FAILED_COLOUR, opacity=0.6, visible=False
        )
        self.failure_label = scene.add_label(
            "/track/failure/label", "", position=(0.0, 0.0, 0.12), anchor="bottom-center"
        )
        self.failed = False
        self.stops = [
            scene.add_box(
                f"/track/stop{'+' if side > 0 else '-'}",
                color=STOP_COLOUR,
                dimensions=STOP,
                visible=False,
            )
            for side in SIDES
        ]
        self.track_limit: float | None = None
        self.hit = 0  # the side of the stop drawn red
        self.set_pole_length(0.5)
        self.set_rail(MIN_RAIL_HALF_LENGTH)

    def _add_wheels(self) -> None:
        about_x = (math.cos(math.pi / 4), math.sin(math.pi / 4), 0.0, 0.0)
        for i, (wx, wy) in enumerate([(-0.13, -0.1), (0.13, -0.1), (-0.13, 0.1), (0.13, 0.1)]):
            self.scene.add_cylinder(
                f"/track/cart/wheel{i}",
                radius=WHEEL_RADIUS,
                height=0.03,
                color=(40, 40, 40),
                wxyz=about_x,
                position=(wx, wy, RAIL_HEIGHT + WHEEL_RADIUS),
            )

    def _add_arrow(self, name: str, colour: tuple[int, int, int]):
        return self.scene.add_arrows(
            name,
            np.array([[[0.0, 0.0, 0.0], [0.1, 0.0, 0.0]]], dtype=np.float32),
            colour,
            shaft_radius=0.018,
            head_radius=0.045,
            head_length=0.08,
            visible=False,
        )

    def set_visible(self, shown: bool) -> None:
        """Show the cart–pole (the tab shows this system) or hide it, its ghost too."""
        for node in (self.track, self.clock):
            if node.visible != shown:
                node.visible = shown

    def legend(self) -> str:
        """The arrows' scales, under the charts."""
        return (
            f"Arrow scale: u, 1 m ≙ {self.force_scale:g} N; d, 1 m ≙ {self.disturbance_scale:g} N."
        )

    def set_pole_length(self, length: float) -> None:
        """Draw the pole from pivot to point mass at ``length`` m."""
        if length == self.pole_length:
            return
        self.pole_length = length
        self.rod.height = length
        self.rod.position = (0.0, 0.0, length / 2)
        self.bob.position = (0.0, 0.0, length)
        self.clock.position = (0.0, 0.0, PIVOT + length + 0.35)

    def set_rail(self, half_length: float) -> None:
        """A rail from −``half_length`` to +``half_length`` m with labelled marks."""
        if half_length == self.half_length:
            return
        self.half_length = half_length
        self.rail.dimensions = (2 * half_length, 0.06, RAIL_HEIGHT)
        self.rail.position = (0.0, 0.0, RAIL_HEIGHT / 2)
        self.floor.width = 2 * half_length + 2.0
        for handle in self.marks:
            handle.remove()
        self.marks = []
        for x in mark_positions(half_length):
            self.marks.append(
                self.scene.add_box(
                    f"/track/marks/tick{x:+.0f}",
                    color=(30, 30, 30),
                    dimensions=(0.012, 0.1, 0.004),
                    position=(float(x), -0.08, RAIL_HEIGHT + 0.002),
                )
            )
            self.marks.append(
                self.scene.add_label(
                    f"/track/marks/label{x:+.0f}",
                    f"{x:g} m",
                    position=(float(x), -0.14, 0.0),
                    anchor="top-center",
                    font_screen_scale=0.8,
                )
            )

    def set_track(self, half_length: float | None) -> None:
        """End stops at ±``half_length`` m of cart travel; None: an endless rail, none."""
        if half_length == self.track_limit:
            return
        self.track_limit = half_length
        for side, stop in zip(SIDES, self.stops, strict=True):
            stop.visible = half_length is not None
            if half_length is not None:
                stop.position = stop_centre(side, half_length)

    def set_swinging(self, swinging: bool) -> None:
        """Hinge the pole in front of the cart and drop the floor below the hanging pole for
        a swing-up; back on top of the cart, the floor under the rail, for any other run."""
        self.swinging = swinging
        pivot = pivot_position(swinging)
        if tuple(self.pole.position) != pivot:
            self.pole.position = self.pivot.position = pivot
            self.axle.visible = swinging
        floor = (0.0, 0.0, floor_height(self.pole_length, swinging))
        if tuple(self.floor.position) != floor:
            self.floor.position = floor

    def show_hit(self, side: int) -> None:
        """Draw the end stop on ``side`` (−1, +1) red, the cart having hit it; 0: none."""
        if side == self.hit:
            return
        self.hit = side
        for stop_side, stop in zip(SIDES, self.stops, strict=True):
            stop.color = FAILED_COLOUR if stop_side == side else STOP_COLOUR

    def load(self, recording: Recording) -> None:
        """Fit the scene to a run: pole length, rail length, end stops, arrow scales, first
        pose."""
        rig = recording.request.rig
        self.set_track(rig.track.half_length if rig and rig.track else None)
        self.show_hit(0)
        self.set_pole_length(recording.request.plant.pole_length)
        self.set_swinging(swing_up.is_swing_up(recording.request))
        self.set_rail(rail_half_length(float(np.abs(recording.column("x")).max())))
        self.force_scale = newtons_per_metre(float(np.abs(recording.column("u")).max()))
        self.disturbance_scale = newtons_per_metre(float(np.abs(recording.disturbance).max()))
        self.offset = 0.0
        self.show_failure(None)
        self.show(recording.pose(0.0))

    def show_failure(self, pose: Pose | None, text: str = "") -> None:
        """Mark where a diverged run failed: the pole turns red and a red marker with
        ``text`` sits at its tip at the last pose; None takes the cue away."""
        failed = pose is not None
        if failed == self.failed:
            return
        self.failed = failed
        colour = FAILED_COLOUR if failed else POLE_COLOUR
        self.rod.color = self.bob.color = colour
        if pose is not None:
            _, y, z = pivot_position(self.swinging)
            tip = (
                pose.x + self.pole_length * math.sin(pose.theta),
                y,
                z + self.pole_length * math.cos(pose.theta),
            )
            self.failure.position = tip
            self.failure_label.text = text
        self.failure.visible = failed

    def show(self, pose: Pose) -> None:
        """Move the nodes to ``pose``; call inside the client's ``atomic()``. Written
        with :mod:`~cartpole_ftc.viewer.writes`: this runs for every frame of every tab."""
        self.offset = follow(self.offset, pose.x)
        writes.move(self.track, (-self.offset, 0.0, 0.0))
        writes.move(self.cart, (pose.x, 0.0, 0.0))
        writes.turn(self.pole, pole_wxyz(pose.theta))
        self._point(self.force, push_arrow(pose.u, self.force_scale, 0.0, BODY_CENTRE))
        self._point(
            self.disturbance,
            push_arrow(pose.d, self.disturbance_scale, -BODY[1] / 2 - 0.04, BODY_CENTRE - 0.04),
        )
        writes.text(self.clock, f"t = {pose.t:.2f} s")

    @staticmethod
    def _point(arrow, points: np.ndarray | None) -> None:
        if points is None:
            writes.show(arrow, False)
            return
        writes.points(arrow, points)
        writes.show(arrow, True)
