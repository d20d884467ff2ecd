"""Facts about the page's HTTP side: viser's client at /, our pages beside the API."""

from __future__ import annotations

import re

import pytest

from cartpole_ftc.viewer.pages import TITLE, VISER_INDEX, web_files


def test_the_root_serves_viser_s_installed_client_uncached_with_our_title(app_client):
    page = app_client.get("/")
    assert page.status_code == 200
    assert page.headers["cache-control"] == "no-cache"
    assert page.headers["content-type"].startswith("text/html")
    assert f"<title>{TITLE}</title>" in page.text
    assert abs(len(page.content) - VISER_INDEX.stat().st_size) < 200


def test_the_api_and_its_docs_still_answer_beside_the_page(app_client):
    assert app_client.get("/api/health").status_code == 200
    assert app_client.get("/docs").status_code == 200


def test_about_is_a_page_of_web_with_its_stylesheet(app_client):
    about = app_client.get("/about")
    assert about.status_code == 200 and about.headers["content-type"].startswith("text/html")
    css = app_client.get("/web/about.css")
    assert css.status_code == 200 and css.headers["content-type"].startswith("text/css")


@pytest.mark.parametrize("name", ["../pyproject.toml", "__init__.py", "nothing.html", ""])
def test_nothing_outside_web_s_files_is_served(app_client, name):
    assert app_client.get(f"/web/{name}").status_code == 404


def test_every_file_in_web_is_listed_except_python():
    names = set(web_files())
    assert {"about.html", "about.css"} <= names
    assert not any(name.endswith(".py") for name in names)


def test_the_about_page_writes_the_method_in_mathml_and_fetches_nothing_remote(app_client):
    text = app_client.get("/about").text
    assert len(re.findall(r"<math[ >]", text)) >= 10
    assert "<script" not in text
    assert not re.search(r"(src|href)=\"(https?:)?//", text)
    assert 'href="/docs"' in text


def test_the_about_page_covers_the_printing_errors_and_the_failing_gains(app_client):
    text = app_client.get("/about").text
    for equation in ("(8.73)", "(8.75)", "(8.76)", "(8.64)", "(8.65)"):
        assert equation in text
    assert "κ" in text and "88" in text and "260" in text


def test_the_about_page_links_a_favicon_that_is_served(app_client):
    link = re.search(r'<link rel="icon" href="([^"]+)"', app_client.get("/about").text)
    assert link is not None
    icon = app_client.get(link.group(1))
    assert icon.status_code == 200 and icon.headers["content-type"] == "image/svg+xml"
    assert icon.text.lstrip().startswith("<svg")
