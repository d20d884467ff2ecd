"""Facts about Markdown as the guides' pages render it: as GitHub shows it, links resolved."""

from __future__ import annotations

import pytest

from cartpole_ftc.viewer.markdown import is_relative, render, slug


@pytest.mark.parametrize(
    ("heading", "anchor"),
    [
        ("What the runs show", "what-the-runs-show"),
        ("Where it works: maps and long jobs", "where-it-works-maps-and-long-jobs"),
        ("The cart–pole (8.71)", "the-cartpole-871"),
        ("`cartpole-ftc classroom`, step by step", "cartpole-ftc-classroom-step-by-step"),
        ("Ĝ and θ_max", "ĝ-and-θ_max"),
        ("Tests and their tiers", "tests-and-their-tiers"),
    ],
)
def test_a_heading_s_id_is_github_s(heading, anchor):
    assert slug(heading) == anchor


def test_every_heading_gets_its_id_and_a_repeated_one_is_numbered():
    html = render("# Guide\n\n## Setup\n\ntext\n\n## Setup\n\n### `code` here\n", str).html
    assert '<h1 id="guide">Guide</h1>' in html
    assert '<h2 id="setup">Setup</h2>' in html and '<h2 id="setup-1">Setup</h2>' in html
    assert '<h3 id="code-here"><code>code</code> here</h3>' in html


def test_relative_links_and_images_go_through_the_resolver_and_nothing_else():
    text = (
        "[a](other.md#part) [b](https://example.org/x) [c](#here) [d](/docs) "
        "![e](../img/x.png) <http://127.0.0.1:8000/>\n"
    )
    seen: list[str] = []
    html = render(text, lambda url: seen.append(url) or f"/served/{url}").html
    assert seen == ["other.md#part", "../img/x.png"]
    assert 'href="/served/other.md#part"' in html and 'src="/served/../img/x.png"' in html
    for kept in ("https://example.org/x", "#here", "/docs", "http://127.0.0.1:8000/"):
        assert f'href="{kept}"' in html


@pytest.mark.parametrize(
    ("url", "relative"),
    [
        ("jobs.md", True),
        ("jobs.md#long-jobs", True),
        ("../img/map.png", True),
        ("#limits", False),
        ("/about", False),
        ("https://example.org/", False),
        ("mailto:someone@example.org", False),
        ("//example.org/x", False),
    ],
)
def test_what_counts_as_relative(url, relative):
    assert is_relative(url) is relative


def test_tables_and_strikethrough_render_as_on_github():
    html = render("| a | b |\n|---|---|\n| 1 \\| 2 | ~~old~~ |\n", str).html
    assert "<table>" in html and "<th>a</th>" in html
    assert "<td>1 | 2</td>" in html and "<s>old</s>" in html


def test_raw_html_is_shown_as_text_not_passed_through():
    html = render('<script>alert(1)</script>\n\nand <b onclick="x()">inline</b>\n', str).html
    assert "<script" not in html and "<b " not in html
    assert "&lt;script&gt;" in html


def test_the_title_and_the_lead_are_plain_text():
    rendered = render("# The `REST` API\n\nThe request *every* run\nstarts from.\n\nMore.\n", str)
    assert rendered.title == "The REST API"
    assert rendered.lead == "The request every run starts from."
