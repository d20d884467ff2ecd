"""The guides: the Markdown pages of ``web/docs/``, as HTML pages in the look of /about.

A guide ``web/docs/<name>.md`` is served at ``/guide/<name>`` and the list of them at
``/guide/``, rendered here from the copy shipped in the package, so a class without
internet reads the same pages as GitHub shows. Each guide is written to read well on
GitHub: it links another as ``other.md#part`` and an image as ``../img/x.png``; served,
those become ``/guide/other#part`` and ``/web/img/x.png`` (:func:`served_url`). Nothing
here reads a path a request names: a name is looked up among the guides that exist.
"""

from __future__ import annotations

import html
import posixpath
from functools import cache
from urllib.parse import urlsplit, urlunsplit

from cartpole_ftc.viewer.markdown import Rendered, render
from cartpole_ftc.viewer.pages import web_files

FOLDER = "docs/"  # the guides' folder inside web/
ROUTE = "/guide/"
# The order a newcomer reads them in; a guide not named here follows, by name.
ORDER = ("page", "rest-api", "jobs", "simulation", "classroom", "development")
INDEX_TITLE = "Guides"
INDEX_LEAD = (
    "Everything the demonstrator does beyond a first look, served by this server so that a "
    'class reads them without internet. The method itself is on <a href="/about">its page</a>.'
)

PAGE = """<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{title} — cartpole-ftc</title>
<link rel="icon" href="/web/favicon.svg" type="image/svg+xml">
<link rel="stylesheet" href="/web/about.css">
<link rel="stylesheet" href="/web/guide.css">
</head>
<body>
<header>
  <nav>{nav}</nav>
</header>
<main class="guide">
{body}
</main>
<footer><nav>{nav}</nav></footer>
</body>
</html>
"""
NAV = " ".join(
    f'<a href="{href}">{text}</a>'
    for href, text in (
        ("/", "← Back to the demonstrator"),
        (ROUTE, INDEX_TITLE),
        ("/about", "About the method"),
        ("/docs", "REST API (/docs)"),
    )
)


def names() -> list[str]:
    """Every guide's name (its file's, without ``.md``), in reading order."""
    found = [
        path.removeprefix(FOLDER).removesuffix(".md")
        for path in web_files()
        if path.startswith(FOLDER) and path.endswith(".md") and "/" not in path[len(FOLDER) :]
    ]
    return sorted(found, key=_reading_order)


def _reading_order(name: str) -> tuple[int, str]:
    return (ORDER.index(name) if name in ORDER else len(ORDER), name)


def guide(name: str) -> Rendered | None:
    """The guide called ``name``, rendered; None if there is none of that name."""
    if name not in names():
        return None
    return _rendered(name)


@cache
def _rendered(name: str) -> Rendered:
    text = web_files()[f"{FOLDER}{name}.md"].read_text(encoding="utf-8")
    return render(text, served_url)


def served_url(url: str) -> str:
    """Where a guide's relative link points once served: another guide's file to its page,
    any other file of ``web/`` to ``/web/…``; its query and fragment kept. A link that
    leaves ``web/`` is returned as written (the guides' tests allow none)."""
    parts = urlsplit(url)
    target = posixpath.normpath(posixpath.join(FOLDER, parts.path))
    if target.startswith("../") or target == "..":
        return url
    if target.startswith(FOLDER) and target.endswith(".md"):
        path = ROUTE + target.removeprefix(FOLDER).removesuffix(".md")
    else:
        path = f"/web/{target}"
    return urlunsplit(("", "", path, parts.query, parts.fragment))


def page(name: str) -> bytes | None:
    """The HTML page of the guide ``name``; None if there is none of that name."""
    rendered = guide(name)
    if rendered is None:
        return None
    return _page(rendered.title, rendered.html)


def index_page() -> bytes:
    """The page that lists every guide with its lead paragraph."""
    items = []
    for name in names():
        rendered = _rendered(name)
        items.append(
            f'<dt><a href="{ROUTE}{name}">{html.escape(rendered.title)}</a></dt>\n'
            f"<dd>{html.escape(rendered.lead)}</dd>"
        )
    listed = "\n".join(items)
    body = f'<h1>{INDEX_TITLE}</h1>\n<p class="lead">{INDEX_LEAD}</p>\n<dl>\n{listed}\n</dl>'

    return _page(INDEX_TITLE, body)


def _page(title: str, body: str) -> bytes:
    return PAGE.format(title=html.escape(title), nav=NAV, body=body).encode()
