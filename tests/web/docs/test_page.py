"""The guide to the page (web/docs/page.md): it has no blocks, and any it gains are held to
the rule; the labels it names are the page's own."""

from __future__ import annotations

from cartpole_ftc.analysis.decades import predicted_ratio
from cartpole_ftc.analysis.studies import STUDIES
from cartpole_ftc.viewer import kicks, reference, studies_panel
from tests.doc_examples import ROOT, Examples

GUIDE = ROOT / "web" / "docs" / "page.md"
EXAMPLES = Examples(GUIDE)


def test_every_block_is_run_or_listed_as_not_runnable():
    EXAMPLES.assert_claimed()


def test_the_buttons_it_names_are_the_pages():
    text = GUIDE.read_text()
    for label in (kicks.LEFT, kicks.RIGHT, kicks.CLEAR, reference.KEEP, reference.CLEAR):
        assert f"**{label}**" in text
    assert f"**{reference.COMPARE_LQR}**" in " ".join(text.split())


def test_the_studies_tab_it_describes_has_the_pages_labels_and_studies():
    text = " ".join(GUIDE.read_text().split())
    for label in (studies_panel.RUN, studies_panel.SHOW, studies_panel.PURE):
        assert f"**{label}**" in text
    assert studies_panel.TOGGLED == "decade-ratio" and len(STUDIES) == 5
    assert f"({predicted_ratio(1):.2f} for ℓ = 1, with γ = 0)" in text
