"""Facts about the guides as the server knows them: which exist, where their links point
once served, and the pages made of them."""

from __future__ import annotations

import html
import re

import pytest

from cartpole_ftc.viewer import guides
from tests.doc_examples import ROOT

ON_DISK = sorted(path.stem for path in (ROOT / "web" / "docs").glob("*.md"))


def test_every_guide_of_web_docs_is_known_in_reading_order():
    assert sorted(guides.names()) == ON_DISK
    known = [name for name in guides.names() if name in guides.ORDER]
    assert known == [name for name in guides.ORDER if name in ON_DISK]


@pytest.mark.parametrize(
    ("written", "served"),
    [
        ("jobs.md", "/guide/jobs"),
        ("classroom.md#limits", "/guide/classroom#limits"),
        ("./rest-api.md", "/guide/rest-api"),
        ("../img/map.png", "/web/img/map.png"),
        ("../about.html", "/web/about.html"),
        ("../about.css?v=1", "/web/about.css?v=1"),
        ("../../README.md", "../../README.md"),  # outside web/: left as written
    ],
)
def test_a_relative_link_points_where_the_server_has_it(written, served):
    assert guides.served_url(written) == served


@pytest.mark.parametrize("name", ["", "nothing", "../pyproject", "docs/jobs", "jobs.md", "JOBS"])
def test_a_name_that_is_no_guide_has_no_page(name):
    assert guides.page(name) is None and guides.guide(name) is None


def test_a_guide_s_page_has_its_title_the_about_look_and_its_body():
    page = guides.page("jobs").decode()
    assert "<title>Jobs and analyses — cartpole-ftc</title>" in page
    assert '<link rel="stylesheet" href="/web/about.css">' in page
    assert '<h1 id="jobs-and-analyses">Jobs and analyses</h1>' in page
    assert 'href="/guide/classroom#limits"' in page and 'src="/web/img/map.png"' in page


def test_every_page_leads_back_to_the_demonstrator_the_method_and_the_index():
    for page in [guides.index_page(), *(guides.page(name) for name in guides.names())]:
        text = page.decode()
        for href in ('href="/"', 'href="/guide/"', 'href="/about"', 'href="/docs"'):
            assert href in text


def test_the_index_lists_every_guide_with_its_title_and_lead():
    index = guides.index_page().decode()
    listed = re.findall(r'<dt><a href="/guide/([^"]+)">([^<]+)</a></dt>', index)
    assert [name for name, _ in listed] == guides.names()
    for name, title in listed:
        rendered = guides.guide(name)
        assert rendered is not None and title == rendered.title
        assert f"<dd>{html.escape(rendered.lead)}</dd>" in index
