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
