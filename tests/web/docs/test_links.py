"""Facts about the guides as files, read where they are written (on GitHub, in a clone):
every relative link and image of the README and the guides names a file that exists and a
heading it has; the guides link nothing outside web/, which the server could not serve;
and every guide has its test module here, which holds its blocks to the rule."""

from __future__ import annotations

import re
from pathlib import Path
from urllib.parse import urlsplit

import pytest

from cartpole_ftc.viewer.markdown import render
from tests.doc_examples import ROOT

WEB = ROOT / "web"
GUIDES = sorted((WEB / "docs").glob("*.md"))
DOCUMENTS = [ROOT / "README.md", *GUIDES]


def links(path: Path) -> list[str]:
    """Every link and image source of a Markdown file that points into this repository."""
    relative: list[str] = []
    html = render(path.read_text(), lambda url: relative.append(url) or url).html
    return relative + re.findall(r'href="(#[^"]*)"', html)


def anchors(path: Path) -> set[str]:
    """The ids of a Markdown file's headings, as GitHub makes them."""
    return set(re.findall(r'<h[1-6] id="([^"]+)"', render(path.read_text(), str).html))


@pytest.mark.parametrize("document", DOCUMENTS, ids=lambda path: path.name)
def test_every_link_names_a_file_and_a_heading_that_exist(document):
    broken = []
    for link in links(document):
        parts = urlsplit(link)
        target = (document.parent / parts.path).resolve() if parts.path else document
        if not target.is_file():
            broken.append(f"{link}: no file {target}")
        elif parts.fragment and parts.fragment not in anchors(target):
            broken.append(f"{link}: no heading #{parts.fragment} in {target.name}")
    assert broken == []


@pytest.mark.parametrize("guide", GUIDES, ids=lambda path: path.name)
def test_a_guide_links_nothing_outside_web(guide):
    outside = [
        link
        for link in links(guide)
        if not (guide.parent / urlsplit(link).path).resolve().is_relative_to(WEB)
    ]
    assert outside == []


def test_the_readme_links_every_guide():
    linked = {urlsplit(link).path for link in links(ROOT / "README.md")}
    assert {f"web/docs/{guide.name}" for guide in GUIDES} <= linked


def test_every_guide_has_its_test_module_here():
    here = Path(__file__).parent
    modules = {g.name: here / f"test_{g.stem.replace('-', '_')}.py" for g in GUIDES}
    missing = [name for name, module in modules.items() if not module.exists()]
    assert missing == []


def test_every_guide_has_a_title_and_a_lead():
    for guide in GUIDES:
        rendered = render(guide.read_text(), str)
        assert rendered.title and len(rendered.lead) > 40, guide.name
