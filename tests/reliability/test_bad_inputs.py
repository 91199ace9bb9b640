"""Every bad input tried on the command line: one line naming the problem, a non-zero exit
status, no traceback, nothing written.

Each row: an id, the command line (``{tmp}`` is the test's directory, ``{file}`` a file
written there from ``FILES``), the text the one-line message must contain and the exit
status. The same table is printed in docs/reliability.md (``python -m
tests.reliability.bad_input_table``).
"""

from __future__ import annotations

import pytest

from rh2_sim.cli import main
from tests.reliability.bad_input_table import BAD_INPUTS, FILES

UNREACHABLE = "tcp://127.0.0.1:1"


def _argv(argv: list[str], tmp) -> list[str]:
    return [a.format(tmp=tmp, **{k: tmp / k for k in FILES}) for a in argv]


def _files(tmp) -> None:
    for name, text in FILES.items():  # bytes: a binary or non-UTF-8 file
        if isinstance(text, bytes):
            (tmp / name).write_bytes(text)
        else:
            (tmp / name).write_text(text, encoding="utf-8")
    (tmp / "finished").mkdir()
    (tmp / "finished" / "summary.json").write_text("earlier result\n")
    (tmp / "a_file").write_text("not a directory\n")
    (tmp / "dangling").symlink_to(tmp / "nowhere")


@pytest.mark.parametrize("row", BAD_INPUTS, ids=[r[0] for r in BAD_INPUTS])
def test_bad_input_gives_one_clear_line(row, tmp_path, capsys, monkeypatch):
    _, argv, expected, status = row
    _files(tmp_path)
    monkeypatch.chdir(tmp_path)  # default run directories (runs/...) land here
    before = sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*"))
    try:
        code = main(_argv(argv, tmp_path))
    except SystemExit as exc:  # argparse's own usage errors
        code = exc.code
    err = capsys.readouterr().err.strip()
    assert code == status, err
    last = err.splitlines()[-1]
    assert expected in last, err
    assert "Traceback" not in err
    if status != 2 or not last.startswith("usage"):  # argparse prints usage + error
        assert len([ln for ln in err.splitlines() if "error" in ln]) == 1, err
    after = sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*"))
    assert after == before, "a failed command wrote or removed files"
    assert (tmp_path / "finished" / "summary.json").read_text() == "earlier result\n"


def test_debug_shows_the_traceback(tmp_path):
    from rh2_sim.errors import ConfigError

    with pytest.raises(ConfigError, match="did you mean 'ipid'"):
        main(["--debug", "joint", "--controller", "ipd"])


def test_help_and_no_command_exit_zero(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["--help"])
    assert exc.value.code == 0
    assert main([]) == 0
    out = capsys.readouterr().out
    for name in ("joint", "tune", "domain", "montecarlo", "walk", "view", "plan", "model"):
        assert name in out
