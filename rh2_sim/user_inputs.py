"""Checks of the text a user gives: run names, file paths, text files (one line each).

Each raises :class:`~rh2_sim.errors.ParameterError` (field, value, what is allowed) or
:class:`~rh2_sim.errors.ConfigError`, so the command line exits 2 before any work.
"""

from __future__ import annotations

import re
from pathlib import Path

from rh2_sim.errors import ConfigError, ParameterError

__all__ = ["NAME_RULE", "check_run_name", "check_path_text", "check_name_list",
           "read_utf8_text", "decode_utf8"]

NAME_MAX_CHARS = 64
"""Longest scenario name [characters]."""

_NAME = re.compile(rf"[A-Za-z0-9_-][A-Za-z0-9._-]{{0,{NAME_MAX_CHARS - 1}}}")

NAME_RULE = (f"1 to {NAME_MAX_CHARS} characters of A-Z a-z 0-9 . _ -, not starting with '.' "
             "(it names the run directory under runs/)")
"""What a scenario ``name`` may be."""


def check_run_name(field: str, value: object) -> str:
    """Return ``value`` if it is a safe scenario name (:data:`NAME_RULE`): one path
    component, so ``runs/<command>-<name>-<time>`` stays a single directory under ``runs/``."""
    if not isinstance(value, str) or not _NAME.fullmatch(value):
        raise ParameterError(field, value, NAME_RULE)
    return value


def check_path_text(field: str, value: object) -> Path:
    """``value`` (a ``str`` or :class:`Path`) as a :class:`Path`; raise if it is empty or
    holds a control character (NUL, newline, …), which no file name of ours needs."""
    if not isinstance(value, str | Path):
        raise ParameterError(field, value, "a file path (a string)")
    text = str(value)
    if not text or any(ord(c) < 32 or ord(c) == 127 for c in text):
        raise ParameterError(field, text, "a file path without control characters "
                                          "(NUL, newline, tab, ...)")
    return Path(text)


def check_name_list(field: str, value: object) -> tuple[str, ...]:
    """``value`` (a list or tuple of distinct non-empty strings) as a tuple."""
    if (not isinstance(value, list | tuple) or not value
            or not all(isinstance(v, str) and v for v in value)):
        raise ParameterError(field, value, "a non-empty list of names (strings)")
    if len(set(value)) != len(value):
        doubles = sorted({v for v in value if value.count(v) > 1})
        raise ParameterError(field, value, "distinct names; repeated: " + ", ".join(doubles))
    return tuple(value)


def read_utf8_text(path: str | Path, what: str, allowed: str = "a UTF-8 TOML file") -> str:
    """The text of the file ``path`` (a ``what``, e.g. ``"scenario file"``); raise
    :class:`ConfigError` naming the file if it cannot be read or is not UTF-8."""
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise ConfigError(f"cannot read {what} {str(path)!r}: {exc.strerror}") from exc
    return decode_utf8(data, f"{what} {str(path)!r}", allowed)


def decode_utf8(data: bytes, where: str, allowed: str) -> str:
    """``data`` decoded as UTF-8; raise :class:`ConfigError` saying ``where`` the first bad
    byte is and what is ``allowed``."""
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{where} is not UTF-8 text (byte 0x{data[exc.start]:02x} at "
                          f"offset {exc.start}); allowed: {allowed}") from exc
