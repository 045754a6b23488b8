"""What every CLI test checks of bad input: exit code 2 and one line on stderr, no traceback."""

from __future__ import annotations

import pytest

from cell.cli import EXIT_BAD_INPUT


def one_line_error(capsys: pytest.CaptureFixture[str], rc: int) -> str:
    """The one stderr line of a command that exited with the bad-input code."""
    err = capsys.readouterr().err
    assert rc == EXIT_BAD_INPUT
    assert "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    return lines[0]


def check_edited_scenario(base: str, edits: tuple[tuple[str, str], ...], words: tuple[str, ...],
                          tmp_path, capsys: pytest.CaptureFixture[str]) -> str:
    """`workcell check` of scenarios/<base>.toml with each `(old, new)` of `edits` made once:
    exit 2, one stderr line naming the edited file and holding every one of `words`; the line."""
    from cell.cli import main
    from cell.scenario.loader import SCENARIOS_DIR
    text = (SCENARIOS_DIR / f"{base}.toml").read_text()
    for old, new in edits:
        assert old in text
        text = text.replace(old, new, 1)
    path = tmp_path / "cell.toml"
    path.write_text(text)
    line = one_line_error(capsys, main(["check", str(path)]))
    assert str(path) in line, line
    for word in words:
        assert word in line, line
    return line
