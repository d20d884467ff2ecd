"""Facts about the page as a browser shows it: it loads cleanly, renders, and stays local."""

from __future__ import annotations

import httpx

from .conftest import open_page
from .support import cart_x


def test_the_page_as_shipped_renders_its_3d_scene_under_the_policy_and_without_errors(
    shipped_lighting, tab
):
    page = tab.page
    canvas = page.locator("canvas").first
    box = canvas.bounding_box()
    assert box is not None and box["width"] > 300 and box["height"] > 300
    page.wait_for_function(
        "() => (window.__viserTestpoints?.rendererInfo?.render?.frame ?? 0) > 10"
    )
    # The rail, the cart and the pole are drawn: a frame of the scene has over 100 triangles
    # (renderer info counts the last render, which may be the environment map's 2-triangle
    # pass as it is prefiltered).
    page.wait_for_function("() => window.__viserTestpoints.rendererInfo.render.triangles > 100")
    assert cart_x(page) == 1.0  # scenario-1 starts at x = 1 m
    tab.wait_settled()  # all it asks for once open (the environment map too) has been asked
    assert tab.requests, "the page made no requests at all"
    assert tab.foreign_requests() == []
    assert tab.violations() == []
    assert tab.errors == []


def test_about_page_is_served_and_links_the_api_docs(server_url):
    about = httpx.get(f"{server_url}/about")
    assert about.status_code == 200
    assert "<math" in about.text and 'href="/docs"' in about.text
    assert "http://" not in about.text and "https://" not in about.text.replace(
        "http://www.w3.org/1998/Math/MathML", ""
    )


def test_try_it_out_runs_the_first_example_of_simulate_and_batch(browser, server_url):
    """In /docs, Try it out then Execute, untouched, answers 200: the body is pre-filled with
    a real request, not a placeholder."""
    context, watched = open_page(browser, server_url, path="/docs")
    try:
        page = watched.page
        for path in ("/api/simulate", "/api/batch"):
            block = page.locator(".opblock", has=page.locator(f'[data-path="{path}"]'))
            block.locator(".opblock-summary").first.click()
            block.get_by_role("button", name="Try it out").click()
            block.get_by_role("button", name="Execute").click()
            status = block.locator(".live-responses-table tbody .response-col_status").first
            status.wait_for(timeout=60_000)
            assert status.inner_text().strip().startswith("200")
    finally:
        context.close()


def test_the_about_page_loads_with_no_failed_request_and_its_icon(browser, server_url):
    context, watched = open_page(browser, server_url, path=None)
    failed: list[str] = []
    watched.page.on("response", lambda r: r.status >= 400 and failed.append(r.url))
    try:
        watched.page.goto(server_url + "/about")
        watched.page.get_by_text("Finite time in a sampled loop").first.wait_for()
        icon = watched.page.evaluate(
            "async () => { const link = document.querySelector('link[rel=icon]');"
            " const r = await fetch(link.href); return [r.status, r.headers.get('content-type')]; }"
        )
        assert icon == [200, "image/svg+xml"]
        assert failed == [] and watched.errors == []
        assert watched.foreign_requests() == []
    finally:
        context.close()
