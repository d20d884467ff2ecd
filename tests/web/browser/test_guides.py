"""The guides in a browser: under the server's Content Security Policy, with nothing failing
and nothing fetched from outside, their images drawn; reached from the 3D page and /about,
and from one another."""

from __future__ import annotations

from .conftest import PHONE, open_page


def test_a_guide_opens_under_the_policy_with_its_images_and_no_error(browser, server_url):
    context, watched = open_page(browser, server_url, path="/guide/jobs")
    failed: list[str] = []
    watched.page.on("response", lambda r: r.status >= 400 and failed.append(r.url))
    try:
        page = watched.page
        page.get_by_role("heading", name="Jobs and analyses").wait_for()
        page.wait_for_load_state("load")
        images = page.evaluate(
            "() => [...document.images].map((i) => [i.complete, i.naturalWidth])"
        )
        assert images and all(done and width > 0 for done, width in images)
        assert watched.violations() == [] and watched.errors == []
        assert failed == [] and watched.foreign_requests() == []
        # A link to another guide, as the file writes it (classroom.md#limits), lands there.
        page.get_by_role("link", name="the limits table").click()
        page.wait_for_url("**/guide/classroom#limits")
        assert page.get_by_role("heading", name="Limits", exact=True).is_visible()
    finally:
        context.close()


def test_the_3d_page_and_the_about_page_lead_to_the_guides(tab, server_url):
    # viser opens its title bar's links in a new tab
    with tab.page.context.expect_page() as opened:
        tab.page.locator('a[href="/guide/"]').first.click()
    page = opened.value
    try:
        page.wait_for_url("**/guide/")
        page.get_by_role("link", name="Classroom and limits").click()
        page.get_by_role("heading", name="How many tabs one server holds").wait_for()
        page.goto(server_url + "/about")
        page.locator('nav a[href="/guide/"]').click()
        page.get_by_role("heading", name="Guides", exact=True).wait_for()
        assert tab.errors == []
    finally:
        page.close()


def test_on_a_phone_wide_tables_and_code_scroll_inside_the_page_not_the_page(browser, server_url):
    context = browser.new_context(viewport=PHONE)
    try:
        page = context.new_page()
        page.goto(server_url + "/guide/classroom")
        page.get_by_role("heading", name="Limits", exact=True).wait_for()
        width = page.evaluate("() => document.documentElement.scrollWidth")
        assert width <= PHONE["width"]
        wide = page.evaluate(
            "() => [...document.querySelectorAll('main table, main pre')]"
            ".filter((e) => e.scrollWidth > e.clientWidth).length"
        )
        assert wide > 0  # the limits table and the logs are wider than a phone, and scroll
    finally:
        context.close()
