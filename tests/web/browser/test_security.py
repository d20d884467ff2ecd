"""The page, the about page and the API docs work under the server's Content Security Policy:
the browser reports no violation, and each still does its job.

The 3D page is checked for violations after every test that loads it (the ``tab`` fixture),
and as shipped, its environment map prefiltered, by ``test_page``."""

from __future__ import annotations

import httpx
import pytest

from cartpole_ftc.service.headers import CONTENT_SECURITY_POLICY, PAGE_POLICY

from .conftest import open_page


def test_the_policies_are_sent_with_the_pages(server_url):
    page = httpx.get(server_url + "/")
    assert page.headers["content-security-policy"] == PAGE_POLICY
    assert page.headers["x-frame-options"] == "DENY"
    docs = httpx.get(server_url + "/docs")
    assert docs.headers["content-security-policy"] == CONTENT_SECURITY_POLICY
    assert "unsafe-eval" not in CONTENT_SECURITY_POLICY


@pytest.mark.parametrize(
    ("path", "shown"),
    [("/docs", "/api/simulate"), ("/about", "Finite-time stabilisation of the cart–pole")],
)
def test_the_docs_and_the_about_page_run_under_the_policy_and_offline(
    browser, server_url, path, shown
):
    context, watched = open_page(browser, server_url, path=path)
    try:
        watched.page.get_by_text(shown).first.wait_for(timeout=20_000)
        watched.wait_settled()
        assert watched.violations() == []
        assert watched.foreign_requests() == []  # Swagger UI's files come from the package
    finally:
        context.close()


def test_a_foreign_site_cannot_frame_the_page(browser, server_url):
    # A page of another origin (here a data: URL) framing the app gets an empty frame.
    context, watched = open_page(browser, server_url, path=None)
    try:
        frame = f'<iframe id="f" src="{server_url}/about"></iframe>'
        watched.page.goto(f"data:text/html,{frame}")  # returns once the frame has loaded
        inner = watched.page.frames[-1]
        inner.wait_for_load_state()
        assert "Finite-time stabilisation" not in inner.content()
    finally:
        context.close()
