#!/usr/bin/python3
"""Write ``resources/translations/SubdivWorkbench.ts``, the Qt Linguist template of every text the
workbench marks for translation, from the sources.

Debian 12 has no ``pylupdate`` for PySide2 installed with FreeCAD, and ``lupdate`` does not know
this code's aliases, so this script reads the Python sources with ``ast`` and collects the string
literals of ``translate(context, text)``, ``QT_TRANSLATE_NOOP(context, text)`` and their local
aliases (``tr``, ``_T``, ``_N``), and of one-argument helpers ``def tr(text): return
translate("Context", text)`` (the cage edit panel's) and the literals given to functions that pass
a parameter to such a helper (``_button("Extrude", "Extrude the selected faces ...", slot)``). Translators copy the template to ``SubdivWorkbench_<lang>.ts``,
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


def one_argument_aliases(tree):
    """``{name: context}`` of the module's ``def name(text): return translate("ctx", text)``
    helpers (a panel's ``tr(text)``): their one-argument calls are marked texts too."""
    out = {}
    for node in ast.walk(tree):
        if not isinstance(node, ast.FunctionDef) or len(node.args.args) != 1 \
                or len(node.body) != 1 or not isinstance(node.body[0], ast.Return):
            continue
        call, param = node.body[0].value, node.args.args[0].arg
        if isinstance(call, ast.Call) and len(call.args) == 2 and \
                getattr(call.func, "id", getattr(call.func, "attr", None)) in FUNCTIONS and \
                isinstance(call.args[0], ast.Constant) and isinstance(call.args[0].value, str) \
                and isinstance(call.args[1], ast.Name) and call.args[1].id == param:
            out[node.name] = call.args[0].value
    return out


def passing_helpers(tree, aliases):
    """``{name: (context, {position: parameter})}`` of the module's functions that pass a
    parameter on to a one-argument helper, directly or through another such function
    (``def _button(text, tip, slot)`` calling ``tr(text)`` and ``tr(tip)``; ``row(.., label, ..)``
    calling ``_label(label)``): the literals given there are marked texts too."""
    known = {name: (ctx, {0: None}) for name, ctx in aliases.items()}
    functions = [n for n in ast.walk(tree) if isinstance(n, ast.FunctionDef)]
    changed = True
    while changed:
        changed = False
        for node in functions:
            params = [a.arg for a in node.args.args]
            for call in ast.walk(node):
                if not (isinstance(call, ast.Call) and isinstance(call.func, ast.Name)
                        and call.func.id in known and call.func.id != node.name):
                    continue
                ctx, marked = known[call.func.id]
                for k in marked:
                    arg = call.args[k] if k < len(call.args) else None
                    if isinstance(arg, ast.Name) and arg.id in params:
                        _, where = known.setdefault(node.name, (ctx, {}))
                        if params.index(arg.id) not in where:
                            where[params.index(arg.id)] = arg.id
                            changed = True
    return {name: v for name, v in known.items() if name not in aliases}


def _literal(node):
    return node.value if isinstance(node, ast.Constant) and isinstance(node.value, str) else None


def messages(path):
    """``[(context, text, line)]`` of the marked literals in one file."""
    with open(path, encoding="utf-8") as f:
        tree = ast.parse(f.read(), path)
    aliases = one_argument_aliases(tree)
    helpers = passing_helpers(tree, aliases)
    found = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Call):
            continue
        fn = node.func
        name = fn.attr if isinstance(fn, ast.Attribute) else getattr(fn, "id", None)
        if len(node.args) == 1 and isinstance(fn, ast.Name) and name in aliases:
            if _literal(node.args[0]) is not None:
                found.append((aliases[name], _literal(node.args[0]), node.lineno))
            continue
        if isinstance(fn, ast.Name) and name in helpers:
            ctx, where = helpers[name]
            given = {k: a for k, a in enumerate(node.args)}
            given.update({k: kw.value for kw in node.keywords for k, p in where.items()
                          if kw.arg == p})
            for k in where:
                if k in given and _literal(given[k]):
                    found.append((ctx, _literal(given[k]), node.lineno))
            continue
        if name not in FUNCTIONS or len(node.args) < 2:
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
