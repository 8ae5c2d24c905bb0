"""Text for a terminal: what a user's file names (teams, roles, branches, broadcasts,
scenarios) is shown, never obeyed. A name may hold ESC (which starts a terminal's escape
sequences: set the title, colours, move the cursor), a C1 control such as CSI (U+009B, the
same in one character), a bidi override (U+202E turns the rest of a line around) or any other
control character; every printer of the command line and the pytest plugin passes its text
through `printable`, which writes each such character as its escape (`\\x1b`, `\\u202e`).
"""

from __future__ import annotations

import unicodedata

# control (C0, DEL, C1), format (bidi marks and overrides, zero-width characters), line and
# paragraph separators, and lone surrogates (undecodable bytes of a file name)
_SHOWN_ESCAPED = frozenset({"Cc", "Cf", "Zl", "Zp", "Cs"})


def _escape(char: str) -> str:
    code = ord(char)
    if code < 0x100:
        return f"\\x{code:02x}"
    if code < 0x10000:
        return f"\\u{code:04x}"
    return f"\\U{code:08x}"


def printable(text: object, lines: bool = False) -> str:
    """`text` (made a string) with every character a terminal would act on written as its
    escape; with `lines`, a newline stays a newline (for text of several lines, such as a
    diagnostic with its quoted source)."""
    text = str(text)
    if text.isprintable():  # (the common case: nothing to do)
        return text
    out = []
    for char in text:
        if char == "\n" and lines:
            out.append(char)
        elif char != " " and unicodedata.category(char) in _SHOWN_ESCAPED:
            out.append(_escape(char))
        else:
            out.append(char)
    return "".join(out)


def is_printable(text: str, lines: bool = False) -> bool:
    """Whether `printable` leaves `text` as it is."""
    return printable(text, lines) == text
