"""The study report: ``report.md`` and ``report.html`` from the same content blocks.

Blocks are tuples: ``("h", level, text)``, ``("p", text)``, ``("table", header, rows)``, ``("img", path, caption)``.
"""
from __future__ import annotations

import html
from pathlib import Path

from railvib.files import atomic_write_text


def to_markdown(blocks) -> str:
    """Render blocks as Markdown."""
    out = []
    for b in blocks:
        if b[0] == "h":
            out.append("#" * b[1] + " " + b[2])
        elif b[0] == "p":
            out.append(b[1])
        elif b[0] == "table":
            header, rows = b[1], b[2]
            out.append("| " + " | ".join(header) + " |")
            out.append("|" + "---|" * len(header))
            out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
        elif b[0] == "img":
            out.append(f"![{b[2]}]({b[1]})\n\n*{b[2]}*")
        out.append("")
    return "\n".join(out)


def to_html(blocks, title: str) -> str:
    """Render blocks as a self-contained HTML page (figures linked relative to it)."""
    e = html.escape
    body = []
    for b in blocks:
        if b[0] == "h":
            body.append(f"<h{b[1]}>{e(b[2])}</h{b[1]}>")
        elif b[0] == "p":
            body.append(f"<p>{e(b[1])}</p>")
        elif b[0] == "table":
            head = "".join(f"<th>{e(str(h))}</th>" for h in b[1])
            rows = "".join("<tr>" + "".join(f"<td>{e(str(c))}</td>" for c in r) + "</tr>" for r in b[2])
            body.append(f"<table><thead><tr>{head}</tr></thead><tbody>{rows}</tbody></table>")
        elif b[0] == "img":
            body.append(f'<figure><img src="{e(str(b[1]))}" alt="{e(b[2])}">'
                        f"<figcaption>{e(b[2])}</figcaption></figure>")
    css = ("body{font-family:sans-serif;max-width:70em;margin:2em auto;padding:0 1em;color:#222}"
           "table{border-collapse:collapse;margin:1em 0;font-size:90%}td,th{border:1px solid #bbb;"
           "padding:.25em .6em;text-align:right}th{background:#eee}img{max-width:100%}"
           "figcaption{font-style:italic;font-size:90%}")
    return (f"<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{e(title)}</title>"
            f"<style>{css}</style></head><body>\n" + "\n".join(body) + "\n</body></html>\n")


def write_report(out_dir, blocks, title: str) -> tuple[Path, Path]:
    """Write ``report.md`` and ``report.html`` into ``out_dir`` atomically."""
    out = Path(out_dir)
    md = atomic_write_text(out / "report.md", to_markdown(blocks))
    ht = atomic_write_text(out / "report.html", to_html(blocks, title))
    return md, ht
