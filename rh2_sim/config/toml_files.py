"""Reading and writing TOML files: the UTF-8 and syntax checks, the schema rule, the writer.

The one schema rule of every TOML file of rh2-sim (scenarios, gains, actuators, written
copies): an optional top-level ``schema = 1``; absent means 1, anything else is refused in
one line. Written files always carry ``schema = 1``.
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

import tomli_w

from rh2_sim.errors import ConfigError
from rh2_sim.user_inputs import read_utf8_text

__all__ = ["SCHEMA", "check_schema", "dump_toml", "load_toml", "loads_toml"]

SCHEMA = 1
"""The version of every TOML format of rh2-sim (top-level ``schema``; absent means this)."""


def check_schema(data: dict[str, Any], where: str) -> dict[str, Any]:
    """``data`` without its top-level ``schema`` key, which must be :data:`SCHEMA` if
    present (``where`` names the file in the message)."""
    if "schema" not in data:
        return data
    value = data["schema"]
    if type(value) is not int or value != SCHEMA:
        raise ConfigError(f"{where}: schema = {value!r} is invalid; allowed: {SCHEMA} "
                          "(the only version of this format; or no schema key)")
    return {k: v for k, v in data.items() if k != "schema"}


def loads_toml(text: str, where: str) -> dict[str, Any]:
    """Parsed TOML ``text`` of ``where`` (e.g. ``"scenario file 'a.toml'"``), schema
    checked and removed (:func:`check_schema`)."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{where} is not valid TOML: {exc}") from exc
    return check_schema(data, where)


def load_toml(path: str | Path, what: str, *, binary_message: bool = False) -> dict[str, Any]:
    """Parsed TOML of the file ``path`` (a ``what``, e.g. ``"scenario file"``).

    Refuses, with one line naming the file: a missing or unreadable file, one that is not
    UTF-8 (:func:`rh2_sim.user_inputs.read_utf8_text`: the offset of the first bad byte;
    with ``binary_message``, as the gains files say it: "is a binary file, not TOML text",
    also for a NUL byte), invalid TOML and a ``schema`` other than :data:`SCHEMA`.
    """
    path = Path(path)
    where = f"{what} {str(path)!r}"
    if not binary_message:
        return loads_toml(read_utf8_text(path, what), where)
    try:
        blob = path.read_bytes()
    except FileNotFoundError as exc:
        raise ConfigError(f"cannot read {where}: not found") from exc
    except OSError as exc:
        raise ConfigError(f"cannot read {where}: {exc.strerror}") from exc
    try:
        if b"\0" in blob:
            raise UnicodeError("NUL byte")
        text = blob.decode("utf-8")
    except UnicodeError as exc:
        raise ConfigError(f"{where} is a binary file, not TOML text") from exc
    return loads_toml(text, where)


def dump_toml(data: dict[str, Any], header_comment: str = "") -> str:
    """``data`` (nested dicts of TOML values, e.g. from :func:`rh2_sim.config.to_dict`) as
    TOML text: ``header_comment`` as leading ``#`` lines, then ``schema = 1``, then the
    values (``tomli-w``; floats as their shortest exact repr, so they load back equal)."""
    lines = [f"# {h}" if h else "#" for h in header_comment.splitlines()]
    body = tomli_w.dumps({"schema": SCHEMA, **{k: v for k, v in data.items() if k != "schema"}})
    return "\n".join(lines) + ("\n" if lines else "") + body
