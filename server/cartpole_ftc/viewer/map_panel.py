"""The Map panel of a tab: a region-of-attraction map as a heatmap in the 3D view.

Pick two fields, their ranges and the resolution; **Run map** runs the map as a background
job with a progress bar and **Cancel**. The map is drawn behind the rail as a wall of square
cells (one batched mesh, so one click reports the cell's index), with the axes' names and
ends as labels and a legend beside it: converged cells on a colour ramp by settling time
(or peak force), completed-without-settling cells grey, diverged cells dark red. Clicking a
cell loads that cell's request into the controls and plays it.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from viser import GuiApi, SceneApi

from cartpole_ftc.analysis.map import MapResult, MapSpec
from cartpole_ftc.merge import get_path
from cartpole_ftc.results import resolve
from cartpole_ftc.service.background import JobService
from cartpole_ftc.viewer.events import from_user
from cartpole_ftc.viewer.jobcontrol import JobControl
from cartpole_ftc.viewer.tab_state import TabState

FIELDS = {
    "x0 [m]": "initial_state.x",
    "ẋ0 [m/s]": "initial_state.x_dot",
    "θ0 [rad]": "initial_state.theta",
    "θ̇0 [rad/s]": "initial_state.theta_dot",
    "M [kg]": "plant.cart_mass",
    "m [kg]": "plant.pole_mass",
    "l [m]": "plant.pole_length",
    "β1": "controller.beta[0]",
    "β2": "controller.beta[1]",
    "β3": "controller.beta[2]",
    "β4": "controller.beta[3]",
    "γ": "controller.gamma",
    "d amplitude [N]": "disturbance.amplitude",
}
COLOUR_BY = {"settling time": "settling_time", "peak force": "peak_force", "status": "status"}
# Viridis at five stops: slow (dark blue) to fast (yellow) settling, or low to high force.
RAMP = np.array([(68, 1, 84), (59, 82, 139), (33, 145, 140), (94, 201, 98), (253, 231, 37)])
CONVERGED, COMPLETED, DIVERGED = (60, 170, 90), (190, 190, 190), (150, 30, 30)
TRIPPED = (214, 51, 132)  # magenta: on neither the ramp nor the failure's red
STATUS_COLOURS = {"completed": COMPLETED, "diverged": DIVERGED, "tripped": TRIPPED}
WALL_Y = 1.2  # m behind the rail
WALL_WIDTH, WALL_HEIGHT = 2.0, 1.5  # m
WALL_BOTTOM = 0.4  # m
QUAD = (
    np.array([(-0.5, 0, -0.5), (0.5, 0, -0.5), (0.5, 0, 0.5), (-0.5, 0, 0.5)], dtype=np.float32),
    np.array([(0, 1, 2), (0, 2, 3)], dtype=np.uint32),
)


def ramp(fractions: np.ndarray) -> np.ndarray:
    """RGB (0–255) of values in [0, 1] on :data:`RAMP` (1 is the top of the ramp)."""
    stops = np.linspace(0.0, 1.0, len(RAMP))
    return np.stack([np.interp(fractions, stops, RAMP[:, k]) for k in range(3)], axis=1)


def cell_colours(result: MapResult) -> tuple[np.ndarray, str]:
    """Each cell's RGB and a legend line for the colour ramp."""
    status = np.array([cell.status for cell in result.cells])
    colours = np.zeros((len(result.cells), 3))
    for name, colour in STATUS_COLOURS.items():
        colours[status == name] = colour
    converged = status == "converged"
    if result.color_by == "status" or not converged.any():
        colours[converged] = CONVERGED
        return colours, "green: converged"
    key = result.color_by
    values = np.array([getattr(c, key) or 0.0 for c in result.cells], dtype=float)[converged]
    low, high = float(values.min()), float(values.max())
    spread = (values - low) / (high - low) if high > low else np.ones_like(values)
    # Fast settling or small force is good: it gets the bright end of the ramp.
    colours[converged] = ramp(1.0 - spread)
    unit = "s" if key == "settling_time" else "N"
    name = key.replace("_", " ")
    return colours, f"yellow → blue: {name} {low:.3g} → {high:.3g} {unit}"


def cell_layout(steps: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """Centres (N, 3) and sizes (N, 3) of the cells, m: first axis across, second up."""
    n0, n1 = steps
    width, height = WALL_WIDTH / n0, WALL_HEIGHT / n1
    i, j = np.divmod(np.arange(n0 * n1), n1)
    x = -WALL_WIDTH / 2 + (i + 0.5) * width
    z = WALL_BOTTOM + (j + 0.5) * height
    centres = np.stack([x, np.full_like(x, WALL_Y), z], axis=1)
    sizes = np.tile([width * 0.94, 1.0, height * 0.94], (n0 * n1, 1))
    return centres, sizes


class MapPanel:
    """The Map tab of one tab's page; ``base()`` gives the tab's current request (None if
    invalid) and ``play(request)`` loads a request into the controls and runs it."""

    def __init__(
        self,
        gui: GuiApi,
        scene: SceneApi,
        jobs: JobService,
        tab: int,
        base: Callable[[], dict[str, Any] | None],
        play: Callable[[dict[str, Any]], None],
    ) -> None:
        self.scene = scene
        self.base = base
        self.play = play
        self.result: MapResult | None = None
        self.clicked: int | None = None  # the last cell clicked
        self.nodes: list[Any] = []
        gui.add_markdown("Where do these settings converge? Sweep two fields.")
        self.first = gui.add_dropdown("Across", tuple(FIELDS), initial_value="x0 [m]")
        self.first_from = gui.add_number("Across from", -3.0, step=0.1)
        self.first_to = gui.add_number("Across to", 3.0, step=0.1)
        self.second = gui.add_dropdown("Up", tuple(FIELDS), initial_value="θ0 [rad]")
        self.second_from = gui.add_number("Up from", -1.4, step=0.1)
        self.second_to = gui.add_number("Up to", 1.4, step=0.1)
        self.steps = gui.add_number("Cells per axis", 21, min=2, max=100, step=1)
        self.colour_by = gui.add_dropdown("Colour by", tuple(COLOUR_BY))
        self.job = JobControl(gui, jobs, tab, "Run map", self.spec, self.show, what="Map")
        self.legend = gui.add_markdown("")
        self.cell_text = gui.add_markdown("")
        for menu in (self.first, self.second):
            menu.on_update(from_user(lambda event: self._default_range(event.target)))

    def spec(self) -> MapSpec:
        """The map the inputs describe, over the tab's current request."""
        base = self.base()
        if base is None:
            raise ValueError("the settings are invalid; fix the marked inputs first")
        steps = int(self.steps.value)
        axes = [
            {"path": FIELDS[menu.value], "from": low.value, "to": high.value, "steps": steps}
            for menu, low, high in (
                (self.first, self.first_from, self.first_to),
                (self.second, self.second_from, self.second_to),
            )
        ]
        return MapSpec.model_validate(
            {"base": base, "axes": axes, "color_by": COLOUR_BY[self.colour_by.value]}
        )

    def show(self, text: str) -> None:
        """Draw a finished map's cells, axes and legend in the 3D view."""
        result = MapResult.model_validate_json(text)
        self.result = result
        for node in self.nodes:
            node.remove()
        colours, ramp_line = cell_colours(result)
        centres, sizes = cell_layout((result.axes[0].steps, result.axes[1].steps))
        cells = self.scene.add_batched_meshes_simple(
            "/map/cells",
            *QUAD,
            batched_wxyzs=np.tile([1.0, 0.0, 0.0, 0.0], (len(centres), 1)),
            batched_positions=centres,
            batched_scales=sizes,
            batched_colors=colours.astype(np.uint8),
            side="double",
            cast_shadow=False,
            receive_shadow=False,
            material="toon3",
            lod="off",  # level-of-detail needs a WebAssembly simplifier; squares need none
        )
        cells.on_click(lambda event: self.pick(event.instance_index))
        self.nodes = [cells, *self._axis_labels(result)]
        counts = result.counts
        self.legend.content = (
            f"**Legend** — {ramp_line}; grey: completed without settling; dark red: "
            f"diverged; magenta: tripped (the rig's track or watchdog). Cells: "
            f"{counts['converged']} converged, {counts['completed']} completed, "
            f"{counts['diverged']} diverged, {counts['tripped']} tripped. Click a cell to play it."
        )

    def pick(self, index: int | None) -> None:
        """A cell was clicked: play its run."""
        if self.result is None or index is None or not 0 <= index < len(self.result.cells):
            return
        self.clicked = index
        cell = self.result.cells[index]
        a, b = self.result.axes
        settling = "never" if cell.settling_time is None else f"{cell.settling_time:.3f} s"
        self.cell_text.content = (
            f"Cell: {a.path} = {cell.values[0]:.4g}, {b.path} = {cell.values[1]:.4g} — "
            f"{cell.status}, settling {settling}, peak |u| {cell.peak_force:.4g} N."
        )
        self.play(self.result.cell_request(index))

    def settings_changed(self, state: TabState) -> None:
        """Nothing to redraw: the map reads the settings when it is run."""

    def close(self) -> None:
        """The tab has gone: stop its job."""
        self.job.close()

    def _axis_labels(self, result: MapResult) -> list[Any]:
        a, b = result.axes
        left, right = -WALL_WIDTH / 2, WALL_WIDTH / 2
        bottom, top = WALL_BOTTOM, WALL_BOTTOM + WALL_HEIGHT
        labels = {
            "across": (f"{a.path} →", (0.0, WALL_Y, bottom - 0.12)),
            "across_low": (f"{a.start:.3g}", (left, WALL_Y, bottom - 0.06)),
            "across_high": (f"{a.stop:.3g}", (right, WALL_Y, bottom - 0.06)),
            "up": (f"{b.path} ↑", (left - 0.3, WALL_Y, (bottom + top) / 2)),
            "up_low": (f"{b.start:.3g}", (left - 0.12, WALL_Y, bottom)),
            "up_high": (f"{b.stop:.3g}", (left - 0.12, WALL_Y, top)),
        }
        return [
            self.scene.add_label(f"/map/{name}", text, position=position, font_screen_scale=0.8)
            for name, (text, position) in labels.items()
        ]

    def _default_range(self, menu: Any) -> None:
        """A field was picked: start from ±20 % of its current value (or ±1 if it is 0)."""
        base = self.base() or {}
        value = get_path(resolve(base).model_dump(), FIELDS[menu.value]) or 0.0
        span = abs(value) * 0.2 or 1.0
        low, high = (
            (self.first_from, self.first_to)
            if menu is self.first
            else (self.second_from, self.second_to)
        )
        low.value, high.value = round(value - span, 4), round(value + span, 4)
