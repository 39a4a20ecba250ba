"""Design files (issue 25, item 6): the format, exact round trips, refusals naming the key.

References: the values read back are compared bit for bit with those written, and the text
is parsed independently by the standard library's tomllib (its floats equal the design's
values, its tables hold exactly the layout's elements); hand-written files for the refusals.
"""

from __future__ import annotations

import math
import os
import re
import tomllib

import numpy as np
import pytest

import lti
from lti.catalogue import enumerate_networks
from lti.design_file import DESIGN_FILE_MAX, design_toml, parse_design, read_design, write_design
from lti.errors import InputError, InputTypeError
from lti.presets import LAYOUTS
from lti.suspension import Suspension

#: Values whose shortest text is long or unusual: a round trip must keep every bit.
AWKWARD = (1 / 3, math.pi * 1e3, np.nextafter(1500.0, 2000.0), 1e-5 * 7, 123456789.0123)


def _catalogue_design() -> Suspension:
    """A network of the catalogue (the largest of a small enumeration), awkward values."""
    net = max(enumerate_networks(springs=2, dampers=1, inerters=1), key=lambda n: len(n.names))
    net = lti.parse_network(net)
    typical = {"k": 2e4, "c": 1500.0, "b": 300.0}  # N/m, N s/m, kg
    vals = [typical[n[0]] * (1 + AWKWARD[i % len(AWKWARD)] / 7) for i, n in enumerate(net.names)]
    return Suspension(net, front=dict(zip(net.names, vals)),
                      rear=dict(zip(net.names, vals[::-1])))


DESIGNS = [Suspension(n) for n in LAYOUTS] + [
    Suspension("S3b", front={"c": 1 / 3}),
    Suspension("k | c", front={"k": 2e4, "c": float(AWKWARD[2])}, rear={"k": 2.2e4, "c": 17.0}),
    _catalogue_design()]


@pytest.mark.parametrize("design", DESIGNS, ids=lambda s: s.layout)
def test_round_trip_is_exact(design, tmp_path):
    path = tmp_path / "design.toml"
    write_design(path, design)
    back = read_design(path)
    assert back == design  # networks, and values bit for bit
    assert np.array_equal(back.X.view(np.uint64), design.X.view(np.uint64))
    assert parse_design(path.read_text()) == design and design_toml(design) == path.read_text()
    # an independent parser reads the same layout and values
    doc = tomllib.loads(path.read_text())["design"]
    assert doc["layout"] == design.layout
    assert doc["front"] == design.front.as_dict() and doc["rear"] == design.rear.as_dict()
    assert list(doc["front"]) == list(design.network.names)


def test_the_format():
    text = design_toml(Suspension("S1"))
    lines = text.splitlines()
    assert lines[0].startswith("# halfcar design file") and "N/m" in lines[0]
    assert lines[1:3] == ["[design]", 'layout = "S1"']
    assert "[design.front]" in lines and "[design.rear]" in lines
    assert "k = 10000.0  # N/m" in lines and "b = 800.0  # kg" in lines
    assert "c = 1759.0  # N s/m" in lines


def test_a_preset_layout_alone_gives_its_values():
    assert parse_design('[design]\nlayout = "s3b"\n') == Suspension("S3b")
    part = parse_design('[design]\nlayout = "S1"\n[design.rear]\nc = 2000.0\n')
    assert part == Suspension("S1", rear={"c": 2000.0})


def test_a_saved_design_reproduces_its_j(tmp_path):
    # the test: reloaded, a design's J is the same to the last printed digit
    s = DESIGNS[-1]
    scen = lti.Scenario(road="B", speed=20.0)
    write_design(tmp_path / "d.toml", s)
    a, b = lti.evaluate(s, scen), lti.evaluate(read_design(tmp_path / "d.toml"), scen)
    assert a.J == b.J and f"{a.J:.4f}" == f"{b.J:.4f}"


W = "design file x.toml"


@pytest.mark.parametrize("text, words", [
    ('[vehicle]\nbody_mass = 1.0\n', "unknown table or key 'vehicle'; a design file holds one"),
    ('layout = "S1"\n', "unknown table or key 'layout'"),
    ('', "no [design] table"),
    ('[design]\nfront = {k = 1.0}\n', "[design] has no layout"),
    ('[design]\nlayout = 3\n', "layout must be a string"),
    ('[design]\nlayout = "S1"\nname = "x"\n', "unknown key 'name' in [design]; the keys are "
                                              "layout, front, rear"),
    ('[design]\nlayout = "S9"\n', "layout: layout 'S9' is neither a preset"),
    ('[design]\nlayout = "k | c"\n[design.front]\nk = 1e4\nc = 1e3\n',
     "[design.rear] has no value for k, c (layout 'k | c' is not a preset"),
    ('[design]\nlayout = "k | c"\n[design.front]\nk = 1e4\n[design.rear]\nk = 1e4\nc = 1e3\n',
     "[design.front] has no value for c"),
    ('[design]\nlayout = "S1"\nfront = 5\n', "design.front must be a table"),
    ('[design]\nlayout = "S1"\n[design.front]\nk = -1.0\n',
     "design.front.k must be positive and finite (N/m), got -1.0"),
    ('[design]\nlayout = "S1"\n[design.front]\nk = 0\n', "design.front.k must be positive"),
    ('[design]\nlayout = "S1"\n[design.rear]\nc = nan\n', "design.rear.c must be positive"),
    ('[design]\nlayout = "S1"\n[design.rear]\nb = inf\n', "design.rear.b must be positive"),
    ('[design]\nlayout = "S1"\n[design.rear]\nb = "800"\n',
     "design.rear.b must be a number (kg)"),
    ('[design]\nlayout = "S1"\n[design.rear]\nb = true\n', "design.rear.b must be a number"),
    ('[design]\nlayout = "S1"\n[design.front]\nk = 1e30\n', "outside the supported spring range"),
    ('[design]\nlayout = "S1"\nlayout = "S2"\n', "not valid TOML"),
])
def test_refusals_name_the_file_and_key(text, words):
    with pytest.raises(InputError, match=f"^{re.escape(W)}: .*{re.escape(words)}"):
        parse_design(text, W)


def test_a_file_for_another_layout_names_both_lists():
    text = design_toml(Suspension("S3b")).replace('layout = "S3b"', 'layout = "S1"')
    with pytest.raises(InputError) as e:
        parse_design(text, W)
    msg = str(e.value)
    assert msg.startswith(f"{W}: [design.front] has values for k1, b, k2, c but layout 'S1' "
                          "has the elements k, b, c (a file for another layout?)")
    assert msg.endswith("unknown: k1, k2")


def test_reading_is_bounded_and_regular(tmp_path):
    with pytest.raises(InputError, match="does not exist"):
        read_design(tmp_path / "none.toml")
    with pytest.raises(InputError, match="is not a regular file"):
        read_design(tmp_path)
    if os.path.exists("/dev/zero"):
        with pytest.raises(InputError, match="design file /dev/zero: it is not a regular"):
            read_design("/dev/zero")
    big = tmp_path / "big.toml"
    big.write_text("#" * (DESIGN_FILE_MAX + 1))
    with pytest.raises(InputError, match=f"at most {DESIGN_FILE_MAX}"):
        read_design(big)
    bad = tmp_path / "bad.toml"
    bad.write_bytes(b'[design]\nlayout = "\xff"\n')
    with pytest.raises(InputError, match="not valid TOML"):
        read_design(bad)
    with pytest.raises(InputTypeError, match="path must be a file name"):
        read_design(3)  # type: ignore[arg-type]


def test_what_cannot_be_written_is_refused(tmp_path):
    batch = Suspension.batch("k | c", [[2e4, 1e3], [3e4, 1e3]], [[2e4, 1e3], [3e4, 1e3]])
    with pytest.raises(InputError, match="one design, got a batch of 2"):
        design_toml(batch)
    two = Suspension.of(Suspension("S1").front, Suspension("S0").rear)
    with pytest.raises(InputError, match="networks differ"):
        write_design(tmp_path / "x.toml", two)
    assert not (tmp_path / "x.toml").exists()
    with pytest.raises(InputTypeError, match="holds a Suspension"):
        design_toml("S1")  # type: ignore[arg-type]


def test_writing_replaces_atomically(tmp_path):
    path = tmp_path / "d.toml"
    write_design(path, Suspension("S1"))
    os.chmod(path, 0o640)
    write_design(path, Suspension("S2"))
    assert read_design(path) == Suspension("S2")
    assert os.stat(path).st_mode & 0o777 == 0o640  # replaced in place, mode kept
    assert [p.name for p in tmp_path.iterdir()] == ["d.toml"]  # no temporary left
