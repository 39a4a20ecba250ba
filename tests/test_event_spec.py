"""The --event option's parser (lti.app.event_spec): forms, and one-line refusals."""

from __future__ import annotations

import pytest

from lti.app.cli.event_spec import EVENT_KINDS, parse_event
from lti.events import Bump, HalfSine, MeasuredProfile, Pothole, Ramp, Step


@pytest.mark.parametrize("text, expected", [
    ("bump:height=0.08,length=0.5", Bump(0.08, 0.5)),
    ("halfsine:height=0.05,length=1", HalfSine(0.05, 1.0)),
    ("pothole:depth=0.05,length=0.4", Pothole(0.05, 0.4)),
    ("step:height=0.1", Step(0.1)),
    ("step:height=-0.1,smoothing=0.2", Step(-0.1, 0.2)),
    ("ramp:height=0.1,length=2", Ramp(0.1, 2.0)),
    (" Bump : length = 0.5 , height = 0.08 ", Bump(0.08, 0.5)),
])
def test_forms(text, expected):
    assert parse_event(text) == expected


def test_profile_form(tmp_path):
    p = tmp_path / "road.csv"
    p.write_text("distance,height\n0,0\n1,0.01\n")
    prof = parse_event(f"profile:{p}")
    assert isinstance(prof, MeasuredProfile) and prof.extent == (0.0, 1.0)


@pytest.mark.parametrize("text, words", [
    ("bump:height=0.08,height=0.1,length=1", "'height' is given more than once"),
    ("bump:height=0.08", "missing key 'length'; bump needs height, length"),
    ("bump:height=0.08,,length=1", "empty item"),
    ("bump:height=0.08,length=1,", "empty item"),
    ("bump:", "empty item"),
    ("bump:hight=1,length=1", "unknown key 'hight'; the keys are height, length"),
    ("step:height=0.1,length=1", "unknown key 'length'; the keys are height, smoothing"),
    ("bump:height=abc,length=1", "--event bump height: expected a number, got 'abc'"),
    ("bump:height0.1,length=1", "expected name=value, got 'height0.1'"),
    ("bump:height=10,length=1", "Bump.height must be positive and at most MAX_HEIGHT"),
    ("bump:height=0.1,length=0", "Bump.length must lie between"),
    ("bump:height=nan,length=1", "--event bump height: expected a finite number, got 'nan'"),
    ("bump", "must be KIND:key=value"),
    ("wave:a=1", "unknown event kind 'wave'"),
    ("profile:", "needs a file name"),
    ("profile:/no/such/file.csv", "it does not exist"),
])
def test_refusals_name_the_option_the_rule_and_the_value(text, words):
    with pytest.raises(ValueError) as info:
        parse_event(text)
    msg = str(info.value)
    assert msg.startswith("--event") and words in msg and "\n" not in msg


def test_bad_profile_rows_keep_the_option_and_the_row(tmp_path):
    p = tmp_path / "road.csv"
    p.write_text("0,0\n1,nan\n")
    with pytest.raises(ValueError, match=r"^--event: profile file .*: row 2"):
        parse_event(f"profile:{p}")


def test_not_a_string_is_a_type_error():
    with pytest.raises(TypeError, match="--event must be a string"):
        parse_event(0.08)


def test_every_kind_is_documented():
    from lti.app.cli.event_spec import EVENT_HELP

    for kind in [*EVENT_KINDS, "profile"]:
        assert f"{kind}:" in EVENT_HELP
