"""The page, the about page and the API docs work under the server's Content Security Policy:
the browser reports no violation, and each still does its job."""

from __future__ import annotations

import httpx
import pytest

from cartpole_ftc.service.headers import CONTENT_SECURITY_POLICY, PAGE_POLICY

from .conftest import open_page
from .support import cart_x, wait_ready

# Records every CSP violation the page reports, from before its first script runs.
WATCH_VIOLATIONS = """
window.__cspViolations = [];
document.addEventListener('securitypolicyviolation', (e) => {
    const where = `${e.sourceFile}:${e.lineNumber}`;
    window.__cspViolations.push(`${e.violatedDirective} ${e.blockedURI} ${where}`);
});
"""


def violations(watched) -> list[str]:
    """The page's reported violations, and console errors that speak of the policy."""
    reported = watched.page.evaluate("() => window.__cspViolations")
    return reported + [e for e in watched.errors if "Content Security Policy" in e]


def watched_page(browser, server_url: str, path: str):
    context, watched = open_page(browser, server_url, path=None)
    watched.page.add_init_script(WATCH_VIOLATIONS)
    watched.page.goto(server_url + path)
    return context, watched


def test_the_policies_are_sent_with_the_pages(server_url):
    page = httpx.get(server_url + "/")
    assert page.headers["content-security-policy"] == PAGE_POLICY
    assert page.headers["x-frame-options"] == "DENY"
    docs = httpx.get(server_url + "/docs")
    assert docs.headers["content-security-policy"] == CONTENT_SECURITY_POLICY
    assert "unsafe-eval" not in CONTENT_SECURITY_POLICY


def test_the_3d_page_runs_under_the_policy(shipped_lighting, browser, server_url):
    context, watched = watched_page(browser, server_url, "/")
    try:
        wait_ready(watched.page)
        watched.page.wait_for_function(
            "() => (window.__viserTestpoints?.rendererInfo?.render?.frame ?? 0) > 10"
        )
        watched.wait_settled()
        assert cart_x(watched.page) == 1.0  # the scene is drawn from the server's state
        assert violations(watched) == []
        assert watched.errors == []
    finally:
        context.close()


@pytest.mark.parametrize(
    ("path", "shown"),
    [("/docs", "/api/simulate"), ("/about", "Finite-time stabilisation of the cart–pole")],
)
def test_the_docs_and_the_about_page_run_under_the_policy(browser, server_url, path, shown):
    context, watched = watched_page(browser, server_url, path)
    try:
        watched.page.get_by_text(shown).first.wait_for(timeout=20_000)
        watched.wait_settled()
        assert violations(watched) == []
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
