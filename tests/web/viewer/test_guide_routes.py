"""Facts about /guide/ as a browser gets it: every guide a page under the same headers as
/about, every link in it answered, and nothing else served under that name."""

from __future__ import annotations

import re
from urllib.parse import urlsplit

import pytest

from cartpole_ftc.viewer import guides

NAMES = guides.names()


@pytest.mark.parametrize("path", ["/guide/", *(f"/guide/{name}" for name in NAMES)])
def test_each_guide_and_the_index_are_pages_under_the_headers_of_about(app_client, path):
    page, about = app_client.get(path), app_client.get("/about")
    assert page.status_code == 200
    assert page.headers["content-type"] == "text/html; charset=utf-8"
    assert page.text.startswith("<!doctype html>") and "<h1" in page.text
    for header in ("content-security-policy", "x-frame-options", "x-content-type-options"):
        assert page.headers[header] == about.headers[header]
    assert page.headers["cache-control"] == "no-cache"


def test_the_guides_answer_without_the_trailing_slash_too(app_client):
    assert app_client.get("/guide").url.path == "/guide/"


@pytest.mark.parametrize(
    "path",
    [
        "/guide/nothing",
        "/guide/..%2fpyproject",
        "/guide/..%2f..%2fpyproject.toml",
        "/guide/%2e%2e%2fabout.html",
        "/guide/jobs.md",
        "/guide/docs%2fjobs",
        "/guide/jobs/extra",
    ],
)
def test_a_name_that_is_no_guide_is_404_and_reads_no_file(app_client, path):
    answer = app_client.get(path)
    assert answer.status_code == 404
    assert "[project]" not in answer.text and "<html" not in answer.text


@pytest.mark.parametrize("name", NAMES)
def test_every_link_and_image_of_a_served_guide_is_answered(app_client, name):
    page = app_client.get(f"/guide/{name}").text
    local = {url for url in re.findall(r'(?:href|src)="([^"]+)"', page) if url.startswith("/")}
    for url in sorted(local):
        parts = urlsplit(url)
        target = app_client.get(parts.path)
        assert target.status_code == 200, url
        if parts.fragment:
            assert f'id="{parts.fragment}"' in target.text, url


def test_a_guide_s_images_are_served_as_images(app_client):
    page = app_client.get("/guide/jobs").text
    sources = re.findall(r'<img src="([^"]+)"', page)
    assert sources
    for source in sources:
        assert app_client.get(source).headers["content-type"] == "image/png"


def test_the_about_page_and_the_class_full_page_link_the_guides(app_client):
    assert 'href="/guide/"' in app_client.get("/about").text
    full = app_client.app.state.capacity.full_page().decode()
    assert 'href="/guide/"' in full
    assert 'href="/guide/classroom#how-many-tabs-one-server-holds"' in full
    assert 'id="how-many-tabs-one-server-holds"' in app_client.get("/guide/classroom").text
