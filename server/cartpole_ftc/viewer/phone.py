"""The page on a phone: a way to the plots from the top of the control sheet.

Below viser's mobile breakpoint the controls and the chart panel share one bottom sheet, the
charts as a collapsed section under every control, some 1,800 px down. A phone's tab gets a
**Plots ↓** button at the top of the sheet that opens that section on its Live plots tab and
scrolls to it (``web/page.css`` makes the sheet span the screen's width).
"""

from __future__ import annotations

import html

from viser import GuiApi

from cartpole_ftc.viewer.scene import PHONE_WIDTH

PLOTS = "Plots ↓"
LIVE_PLOTS = "Live plots"  # the chart panel's first tab, whose label the section shows

# Open the section (its collapsed bar is a paragraph of its tab labels; opened, a tab strip),
# then choose its first tab and bring it to the top of the sheet.
_OPEN = (
    "const find=(s)=>[...document.querySelectorAll(s)]"
    f".find((e)=>e.textContent.trim().startsWith('{LIVE_PLOTS}'));"
    "if(!find('[role=tab]')){const bar=find('p');if(bar)bar.click()}"
    "setTimeout(()=>{const tab=find('[role=tab]');"
    "if(tab){tab.click();tab.scrollIntoView({block:'start'})}},300)"
)


def on_phone(css_width: int) -> bool:
    """Whether a window ``css_width`` CSS px wide gets viser's mobile layout (0: unknown)."""
    return 0 < css_width < PHONE_WIDTH


def add_plots_button(gui: GuiApi) -> None:
    """The **Plots ↓** button, as HTML: viser's own buttons call the server, and this one
    only moves the page."""
    gui.add_html(
        f'<button type="button" onclick="{html.escape(_OPEN)}" style="width:100%;'
        "padding:6px;font-size:14px;cursor:pointer;border:1px solid #ced4da;"
        f'border-radius:4px;background:#f8f9fa">{html.escape(PLOTS)}</button>'
    )
