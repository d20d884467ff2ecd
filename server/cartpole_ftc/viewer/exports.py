"""Export of one tab's run: CSV and JSON downloads, the request as JSON and as ``curl``.

The files are what ``POST /api/simulate`` answers for the same request: the result of
:func:`cartpole_ftc.simulate`, written by the core's own CSV writer
(:func:`cartpole_ftc.export.result_to_csv`) or as the result's JSON. The request and the
``curl`` command are shown as text, selectable and with a Copy button, because clipboard
access is refused to pages served over plain http on a classroom network.
"""

from __future__ import annotations

import html
import json
from typing import Any

from viser import ClientHandle, GuiApi, Icon

from cartpole_ftc.export import result_to_csv
from cartpole_ftc.results import simulate
from cartpole_ftc.schema import SimulationRequest
from cartpole_ftc.viewer.events import from_user
from cartpole_ftc.viewer.tab_state import TabState

SIMULATE_PATH = "/api/simulate"

COPIED = "Copied"  # what a Copy button says once it has copied, for COPIED_FOR ms
NOT_COPIED = "Selected: press Ctrl+C"  # when the browser refuses to copy
COPIED_FOR = 2000  # ms

# Select the text area before the button and copy it: the clipboard API where the page is
# allowed to use it (https or localhost), else the selection stays for Ctrl+C. The button
# says which happened, then takes its label back: a click must be seen to have done something.
_COPY = (
    "const button=this,label=button.dataset.label||button.textContent,"
    "area=button.previousElementSibling;button.dataset.label=label;area.select();"
    "const say=(ok)=>{button.textContent=ok?'" + COPIED + "':'" + NOT_COPIED + "';"
    "clearTimeout(button.copyTimer);"
    "button.copyTimer=setTimeout(()=>{button.textContent=label}," + str(COPIED_FOR) + ")};"
    "if(navigator.clipboard&&window.isSecureContext){"
    "navigator.clipboard.writeText(area.value).then(()=>say(true),()=>say(false))}"
    "else{say(document.execCommand('copy'))}"
)


def request_json(request: dict[str, Any]) -> str:
    """The request as compact JSON, as sent to ``POST /api/simulate``."""
    return json.dumps(request, ensure_ascii=False, separators=(",", ": "))


def shell_quote(text: str) -> str:
    """``text`` in single quotes for a POSIX shell."""
    return "'" + text.replace("'", "'\\''") + "'"


def curl_command(request: dict[str, Any], origin: str, csv: bool = False) -> str:
    """A ``curl`` command that posts ``request`` to this server's simulate endpoint."""
    url = f"{origin}{SIMULATE_PATH}" + ("?format=csv" if csv else "")
    return (
        f"curl -X POST {shell_quote(url)} \\\n"
        "  -H 'Content-Type: application/json' \\\n"
        f"  -d {shell_quote(request_json(request))}"
    )


def file_stem(request: dict[str, Any]) -> str:
    """``cartpole-scenario-1`` or, once a field was changed, ``cartpole-scenario-1-custom``."""
    preset = request.get("preset") or "custom"
    changed = any(key != "preset" for key in request)
    return f"cartpole-{preset}" + ("-custom" if changed else "")


def copyable(title: str, text: str, rows: int, test_id: str, button: str = "Copy") -> str:
    """A read-only text area with the text and a Copy button (labelled ``button``) under it."""
    return (
        f'<div style="margin:0 0 8px 0"><div style="font-size:12px;color:#555">{title}</div>'
        f'<textarea readonly rows="{rows}" data-testid="{test_id}" '
        'style="width:100%;box-sizing:border-box;font:11px/1.35 ui-monospace,monospace;'
        'resize:vertical;white-space:pre;overflow:auto">'
        f"{html.escape(text)}</textarea>"
        f'<button type="button" onclick="{html.escape(_COPY)}" '
        'style="font-size:12px;padding:2px 10px;margin-top:2px;cursor:pointer">'
        f"{html.escape(button)}</button>"
        "</div>"
    )


def export_html(request: dict[str, Any], origin: str) -> str:
    """The request as JSON and as curl commands (JSON and CSV answers)."""
    return (
        copyable("Request (JSON body of POST /api/simulate)", request_json(request), 3, "request")
        + copyable("curl — the result as JSON", curl_command(request, origin), 4, "curl")
        + copyable("curl — the result as CSV", curl_command(request, origin, True), 4, "curl-csv")
    )


class Exports:
    """The export inputs of one tab; :meth:`update` follows the tab's current request."""

    def __init__(self, gui: GuiApi, client: ClientHandle, origin: str) -> None:
        self.client = client
        self.origin = origin
        self.request: dict[str, Any] | None = None
        self.resolved: SimulationRequest | None = None
        self.csv = gui.add_button("Download CSV", icon=Icon.DOWNLOAD)
        self.json = gui.add_button("Download JSON", icon=Icon.DOWNLOAD)
        gui.add_markdown(
            "The files hold the run for the settings above, exactly as "
            "`POST /api/simulate` computes it."
        )
        self.text = gui.add_html("")
        self.csv.on_click(from_user(lambda _: self._send("csv")))
        self.json.on_click(from_user(lambda _: self._send("json")))

    def update(self, request: dict[str, Any] | None, resolved: SimulationRequest | None) -> None:
        """Show ``request``; None while an input is invalid (nothing can be exported)."""
        self.request, self.resolved = request, resolved
        self.csv.disabled = self.json.disabled = resolved is None
        if request is not None:
            self.text.content = export_html(request, self.origin)

    def settings_changed(self, state: TabState) -> None:
        """Follow the tab's request (nothing to export while it is invalid)."""
        valid = state.resolved is not None
        self.update(state.request if valid else None, state.resolved)

    def close(self) -> None:
        """Nothing runs for the exports."""

    def _send(self, kind: str) -> None:
        request, resolved = self.request, self.resolved
        if request is None or resolved is None:
            return
        result = simulate(resolved)
        body = result_to_csv(result) if kind == "csv" else result.model_dump_json()
        name = f"{file_stem(request)}.{kind}"
        self.client.send_file_download(name, body.encode(), save_immediately=True)
