"""The progress bar: drawn on a terminal naming the tasks in work, nothing in CI or when the stream is not one."""

import io

from robustlv.runner import Progress


class Terminal(io.StringIO):
    def isatty(self):
        return True


def test_a_terminal_gets_a_bar_naming_the_slices_in_work(monkeypatch):
    monkeypatch.delenv("CI", raising=False)
    stream = Terminal()
    progress = Progress(3, stream=stream)
    progress.show(["T80", "T100"])
    progress.finished(["T100"])
    progress.finished([])
    progress.finished([])
    text = stream.getvalue()
    assert "0/3 slices, running T80, T100" in text and "1/3 slices, running T100" in text
    assert text.endswith("3/3 slices\n") and "[" + "#" * 30 + "]" in text


def test_no_bar_off_a_terminal_or_in_ci(monkeypatch):
    plain = io.StringIO()
    Progress(2, stream=plain).finished(["T80"])
    assert plain.getvalue() == ""
    monkeypatch.setenv("CI", "true")
    terminal = Terminal()
    Progress(2, stream=terminal).finished(["T80"])
    assert terminal.getvalue() == ""
