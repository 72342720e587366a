"""Progress of a long command: on a terminal only (pipeclog.cli.commands.progress)."""

from __future__ import annotations

import io
import time

from pipeclog.cli.commands import progress


class _Terminal(io.StringIO):
    def isatty(self):
        return True


def test_progress_on_a_terminal_gives_done_rate_and_time_left():
    out = _Terminal()
    progress(10, 40, time.perf_counter() - 5.0, stream=out)
    text = out.getvalue()
    assert text.startswith("\r10/40 trials, ") and "a second" in text and "s left" in text
    # 2 a second, 30 left: about 15 s
    assert " 15 s left" in text or " 14 s left" in text or " 16 s left" in text, text
    progress(None, 40, 0.0, stream=out)
    assert out.getvalue().endswith("\n")


def test_progress_piped_says_nothing():
    out = io.StringIO()
    progress(10, 40, time.perf_counter() - 5.0, stream=out)
    progress(None, 40, 0.0, stream=out)
    assert out.getvalue() == ""
