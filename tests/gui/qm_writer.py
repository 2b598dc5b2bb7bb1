"""A minimal Qt ``.qm`` writer for tests (Debian 12 ships no ``lrelease`` with FreeCAD): the
messages, their hash table and the language block, in the layout QTranslator reads
(qtbase/src/corelib/kernel/qtranslator.cpp). Translators use Qt Linguist's lrelease instead."""

import struct

MAGIC = bytes([0x3C, 0xB8, 0x64, 0x18, 0xCA, 0xEF, 0x9C, 0x95,
               0xCD, 0x21, 0x1C, 0xBF, 0x60, 0xA1, 0xBD, 0xDD])
HASHES, MESSAGES, LANGUAGE = 0x42, 0x69, 0xA7
TAG_END, TAG_TRANSLATION, TAG_SOURCE, TAG_CONTEXT = 1, 3, 6, 7


def elf_hash(data):
    h = 0
    for byte in data:
        h = ((h << 4) + byte) & 0xFFFFFFFF
        g = h & 0xF0000000
        if g:
            h ^= g >> 24
        h &= ~g & 0xFFFFFFFF
    return h or 1


def write_qm(path, messages, language="de"):
    """``messages``: ``{(context, source): translation}``."""
    body, table = b"", []
    for (context, source), text in sorted(messages.items()):
        src, ctx, tr = source.encode(), context.encode(), text.encode("utf-16-be")
        table.append((elf_hash(src), len(body)))
        body += (struct.pack(">BI", TAG_TRANSLATION, len(tr)) + tr +
                 struct.pack(">BI", TAG_SOURCE, len(src)) + src +
                 struct.pack(">BI", TAG_CONTEXT, len(ctx)) + ctx + bytes([TAG_END]))
    hashes = b"".join(struct.pack(">II", h, off) for h, off in sorted(table))
    lang = language.encode()
    with open(path, "wb") as f:
        f.write(MAGIC)
        for tag, data in ((LANGUAGE, lang), (HASHES, hashes), (MESSAGES, body)):
            f.write(struct.pack(">BI", tag, len(data)) + data)
