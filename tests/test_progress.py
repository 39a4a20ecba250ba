"""Progress on stderr (lti.app.progress), the bench's in-place section update and its
fair-share model of a loaded machine."""

import io

from lti.app.bench.__main__ import merge_sections
from lti.app.progress import progress_line, stage, terminal_bar


class _Terminal(io.StringIO):
    def isatty(self):
        return True


def test_terminal_bar_only_on_a_terminal_and_closes_at_the_end():
    assert terminal_bar("x", stream=io.StringIO()) is None  # a pipe or a log: no bar
    term = _Terminal()
    bar = terminal_bar("design", stream=term)
    for done in (1, 5, 10):
        bar(done, 10)
    text = term.getvalue()
    assert text.startswith("\rdesign:   0%|")  # tqdm throttles the updates in between
    assert bar.bar is None and text.endswith("\r")  # closed (and cleared) at the total


def test_stage_writes_a_line_before_and_one_with_the_time_after():
    out = io.StringIO()
    with stage("tables: the PSO", stream=out):
        pass
    first, second = out.getvalue().splitlines()
    assert first == "tables: the PSO ..."
    assert second.startswith("tables: the PSO: ") and second.endswith(" s")


def test_bench_only_replaces_its_own_sections():
    old = ["# Benchmarks", "", "old header", "", "## A", "a1", "", "## B", "b1", ""]
    new = ["# Benchmarks", "", "new header", "", "## B", "b2", "", "## C", "c2", ""]
    assert merge_sections(old, new) == ["# Benchmarks", "", "new header", "", "## A", "a1", "",
                                        "## B", "b2", "", "## C", "c2", ""]


def test_a_long_bench_section_runs_only_when_named(tmp_path, monkeypatch):
    """``make bench`` leaves out :data:`LONG` (the whole six-element catalogue, about 90
    minutes); ``--only`` names it, and its part joins the existing file."""
    from lti.app.bench import __main__ as bench

    assert not set(bench.LONG) & set(bench.SECTIONS)
    assert [s.__name__ for s in bench.LONG] == ["bench_catalogue6", "bench_fullcar_catalogue"]

    def fake(lines):
        lines += ["## Long", "measured", ""]
    fake.__name__ = "bench_catalogue6"
    monkeypatch.setattr(bench, "LONG", [fake])
    out = tmp_path / "bench.md"
    out.write_text("# Benchmarks\n\nheader\n\n## A\na1\n")
    bench.main(["--out", str(out), "--only", "bench_catalogue6"])
    text = out.read_text()
    assert "## A\na1\n" in text and text.endswith("## Long\nmeasured\n\n")



def test_progress_line_has_the_elapsed_time_and_what_is_left():
    """The time left is the mean time per unit so far times the units left (by hand:
    9 s for 3 units, 2 left: 6 s); none once the run is complete."""
    assert progress_line(3, 5, 9.0, "run 3: J = 0.95") == \
        "  [3/5] run 3: J = 0.95  (9.0 s elapsed, about 6.0 s left)"
    assert progress_line(2, 2, 42.2, "run 2") == "  [2/2] run 2  (42 s elapsed)"
