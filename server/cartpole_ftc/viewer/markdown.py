"""Markdown rendered as GitHub shows it, so that one file reads alike there and served here.

CommonMark with GitHub's tables and strikethrough (markdown-it-py). Raw HTML in the text is
shown as text, not passed through: the guides need none, and a page that can carry no
markup of its own needs no sanitiser. Each heading gets the id GitHub gives it (see
:func:`slug`), so a link to ``guide.md#a-heading`` lands on the same heading in both places;
every relative link and image source goes through a function that says where it points
once served, since a file's neighbours on GitHub are not at the same addresses here.
"""

from __future__ import annotations

import itertools
import unicodedata
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from urllib.parse import urlsplit

from markdown_it import MarkdownIt
from markdown_it.token import Token

Resolve = Callable[[str], str]  # a relative URL as written → where it points when served


@dataclass(frozen=True)
class Rendered:
    """A Markdown text as HTML, with its title (the first level-1 heading) and its lead (the
    first paragraph), both as plain text."""

    html: str
    title: str
    lead: str


def render(text: str, resolve: Resolve) -> Rendered:
    """``text`` as HTML, headings anchored as on GitHub and relative URLs ``resolve``d."""
    parser = MarkdownIt("commonmark", {"html": False}).enable(["table", "strikethrough"])
    tokens = parser.parse(text)
    _anchor_headings(tokens)
    for token in _inline_tokens(tokens):
        for attribute in ("href", "src"):
            url = token.attrGet(attribute)
            if isinstance(url, str) and is_relative(url):
                token.attrSet(attribute, resolve(url))
    html = parser.renderer.render(tokens, parser.options, {})
    title = _first_text(tokens, "heading_open", "h1")
    return Rendered(html, title, _first_text(tokens, "paragraph_open"))


def is_relative(url: str) -> bool:
    """Whether ``url`` names a file beside its page (``other.md#part``, ``../img/x.png``),
    not another site, an absolute path or a part of the same page."""
    parts = urlsplit(url)
    return not (parts.scheme or parts.netloc or url.startswith(("/", "#")) or not parts.path)


def slug(text: str) -> str:
    """A heading's id as GitHub makes it: lowercased; letters, digits, marks, ``_``, ``-``
    and spaces kept, every other character dropped; each space a hyphen."""
    kept = (c for c in text.lower() if c in " -" or unicodedata.category(c)[0] in "LMN" or c == "_")
    return "".join(kept).replace(" ", "-")


def _anchor_headings(tokens: list[Token]) -> None:
    """Give every heading its GitHub id; a repeated one gets ``-1``, ``-2`` … as there."""
    taken: set[str] = set()
    for opening, inline in _blocks(tokens):
        if opening.type != "heading_open":
            continue
        base = slug(_plain(inline))
        anchor, repeat = base, 0
        while anchor in taken:
            repeat += 1
            anchor = f"{base}-{repeat}"
        taken.add(anchor)
        opening.attrSet("id", anchor)


def _blocks(tokens: list[Token]) -> Iterator[tuple[Token, Token]]:
    """Each block that holds text (heading, paragraph, table cell): its opening token and
    the inline run that follows it."""
    for opening, inline in itertools.pairwise(tokens):
        if inline.type == "inline":
            yield opening, inline


def _inline_tokens(tokens: list[Token]) -> Iterator[Token]:
    """Every token of the text's inline runs: links and images among them."""
    for token in tokens:
        yield from token.children or ()


def _plain(inline: Token) -> str:
    """An inline run's text as a reader sees it: code without its backticks, a link as its
    words, a line break as a space."""
    parts = []
    for token in inline.children or ():
        if token.type in ("text", "code_inline"):
            parts.append(token.content)
        elif token.type in ("softbreak", "hardbreak"):
            parts.append(" ")
    return "".join(parts)


def _first_text(tokens: list[Token], kind: str, tag: str | None = None) -> str:
    """The plain text of the first block of ``kind`` (and ``tag``); empty if there is none."""
    for opening, inline in _blocks(tokens):
        if opening.type == kind and tag in (None, opening.tag):
            return " ".join(_plain(inline).split())
    return ""
