"""A single self-contained HTML file from the Markdown report (figures inlined as base64)."""

from __future__ import annotations

import base64
import html
import re
from pathlib import Path

import markdown
import nh3

CSS = """
body { font-family: -apple-system, Segoe UI, Helvetica, Arial, sans-serif; max-width: 980px;
       margin: 2em auto; padding: 0 1em; line-height: 1.45; color: #222; }
table { border-collapse: collapse; margin: 0.8em 0; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: left; }
th { background: #f3f3f3; }
img { max-width: 100%; }
code { background: #f5f5f5; padding: 0 0.2em; }
pre { background: #f5f5f5; padding: 0.6em; overflow-x: auto; }
h1 { border-bottom: 2px solid #333; } h2 { border-bottom: 1px solid #aaa; margin-top: 1.6em; }
"""


# What Markdown of a report produces; anything else in the text (a <script> in a description) is
# removed by nh3's allow-list sanitiser rather than passed through.
ALLOWED_TAGS = {"a", "p", "h1", "h2", "h3", "h4", "h5", "h6", "table", "thead", "tbody", "tr", "th", "td",
                "ul", "ol", "li", "code", "pre", "em", "strong", "img", "br", "hr", "blockquote", "sub", "sup"}
ALLOWED_ATTRIBUTES = {"img": {"src", "alt", "title"}, "a": {"href", "title"}, "th": {"align", "style"},
                      "td": {"align", "style"}, "h1": {"id"}, "h2": {"id"}, "h3": {"id"}, "h4": {"id"}}


def _slug(value: str, separator: str) -> str:
    from .markdown import slug

    return slug(value)


def to_html(md_text: str, base_dir: Path, title: str, figures: str = "figures") -> str:
    """Render Markdown to sanitised HTML; PNG figures of the report's own ``figures`` folder are
    embedded (base64) so one file travels alone, and every other image source is dropped."""
    body = markdown.markdown(md_text, extensions=["tables", "fenced_code", "toc"],
                             extension_configs={"toc": {"slugify": _slug}})
    body = nh3.clean(body, tags=ALLOWED_TAGS, attributes=ALLOWED_ATTRIBUTES, url_schemes={"http", "https"},
                     link_rel=None)
    fig_root = (Path(base_dir) / figures).resolve()

    def inline(match: re.Match) -> str:
        src = html.unescape(match.group(1))
        path = (Path(base_dir) / src).resolve()
        if path.parent != fig_root or path.suffix != ".png" or not path.is_file():
            return 'src=""'
        data = base64.b64encode(path.read_bytes()).decode("ascii")
        return f'src="data:image/png;base64,{data}"'

    body = re.sub(r'src="([^"]*)"', inline, body)
    return (f"<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{html.escape(title)}</title>"
            f"<style>{CSS}</style></head><body>\n{body}\n</body></html>\n")
