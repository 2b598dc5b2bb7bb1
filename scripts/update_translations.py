#!/usr/bin/python3
"""Write ``resources/translations/SubdivWorkbench.ts``, the Qt Linguist template of every text the
workbench marks for translation, from the sources.

Debian 12 has no ``pylupdate`` for PySide2 installed with FreeCAD, and ``lupdate`` does not know
this code's aliases, so this script reads the Python sources with ``ast`` and collects the string
literals of ``translate(context, text)``, ``QT_TRANSLATE_NOOP(context, text)`` and their local
aliases (``tr``, ``_T``, ``_N``). Translators copy the template to ``SubdivWorkbench_<lang>.ts``,
translate it in Qt Linguist and release ``SubdivWorkbench_<lang>.qm`` next to it; the workbench
loads them with ``FreeCADGui.addLanguagePath`` + ``updateLocale``.

    /usr/bin/python3 scripts/update_translations.py          # rewrite the template
    /usr/bin/python3 scripts/update_translations.py --check  # exit 1 when it is out of date
"""

import ast
import os
import sys
from xml.sax.saxutils import escape

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TS = os.path.join(ROOT, "resources", "translations", "SubdivWorkbench.ts")
FUNCTIONS = {"translate", "QT_TRANSLATE_NOOP", "tr", "_T", "_N"}


def sources():
    yield os.path.join(ROOT, "InitGui.py")
    for folder in ("app", "gui"):
        base = os.path.join(ROOT, "SubdivWorkbench", folder)
        for name in sorted(os.listdir(base)):
            if name.endswith(".py"):
                yield os.path.join(base, name)


def messages(path):
    """``[(context, text, line)]`` of the marked literals in one file."""
    with open(path, encoding="utf-8") as f:
        tree = ast.parse(f.read(), path)
    found = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Call) or len(node.args) < 2:
            continue
        fn = node.func
        name = fn.attr if isinstance(fn, ast.Attribute) else getattr(fn, "id", None)
        if name not in FUNCTIONS:
            continue
        ctx, text = node.args[:2]
        if isinstance(ctx, ast.Constant) and isinstance(ctx.value, str) and \
                isinstance(text, ast.Constant) and isinstance(text.value, str):
            found.append((ctx.value, text.value, node.lineno))
    return found


def collect():
    """``{context: {text: [(relative path, line)]}}`` (the template names files, not lines, so
    that edits elsewhere in a file leave it unchanged)."""
    out = {}
    for path in sources():
        rel = os.path.relpath(path, os.path.dirname(TS))
        for ctx, text, line in messages(path):
            out.setdefault(ctx, {}).setdefault(text, []).append((rel, line))
    return out


def render(catalogue):
    lines = ['<?xml version="1.0" encoding="utf-8"?>', "<!DOCTYPE TS>",
             '<TS version="2.1">']
    for ctx in sorted(catalogue):
        lines += ["<context>", f"    <name>{escape(ctx)}</name>"]
        for text in sorted(catalogue[ctx]):
            lines.append("    <message>")
            for rel in sorted({rel for rel, _line in catalogue[ctx][text]}):
                lines.append(f'        <location filename="{escape(rel)}"/>')
            lines += [f"        <source>{escape(text)}</source>",
                      '        <translation type="unfinished"></translation>', "    </message>"]
        lines.append("</context>")
    lines.append("</TS>")
    return "\n".join(lines) + "\n"


def main(argv):
    text = render(collect())
    if "--check" in argv:
        current = open(TS, encoding="utf-8").read() if os.path.exists(TS) else ""
        if current != text:
            print(f"{TS} is out of date: run {sys.argv[0]}", file=sys.stderr)
            return 1
        return 0
    os.makedirs(os.path.dirname(TS), exist_ok=True)
    with open(TS, "w", encoding="utf-8") as f:
        f.write(text)
    n = sum(len(v) for v in collect().values())
    print(f"wrote {TS}: {n} messages")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
