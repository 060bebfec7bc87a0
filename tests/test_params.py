"""Parameter set: every bad-input error names the field, the value and the limit; files
round-trip exactly."""

from __future__ import annotations

import json
import math
from dataclasses import fields

import pytest

from harness.cli import main as cli_main
from harness.params import ParameterError, Params, describe, field_names

KINDS = {f.name: f.metadata["kind"] for f in fields(Params)}
POSITIVE = [n for n, k in KINDS.items() if k == "positive"]
MASSES = ["m_A", "m_B", "m_C", "m_R", "body_mass"]
LENGTHS = ["v", "B", "b", "A", "a", "R1", "R2", "height"]
INERTIAS = ["J_A", "J_B", "J_R"]


def _message(**changes: object) -> str:
    with pytest.raises(ParameterError) as info:
        Params(**changes)
    return str(info.value)


def test_defaults_are_table_1() -> None:
    p = Params()
    table1 = dict(
        h=0.05, v=0.69, B=0.3196, b=0.1995, A=0.2667, a=0.2006, R1=0.2794, R2=0.3048,
        J_R=0.3716, J_B=0.0333, J_A=0.0453, m_A=2.84, m_B=3.45, m_R=4.00, m_C=75.714,
        g=9.81, F_roll=-30.0, eta_deg=0.0, phi0_deg=65.0, phi_f_deg=145.0,
    )  # fmt: skip
    for name, value in table1.items():
        assert getattr(p, name) == value, name
    assert p.speed == 1.0
    assert p.push_distance == pytest.approx(0.3048 * math.radians(80.0), rel=1e-15)


def test_every_mass_length_and_inertia_is_checked_positive() -> None:
    """Masses, lengths and inertias are all of kind 'positive' (nothing slipped through)."""
    for name in MASSES + LENGTHS + INERTIAS + ["speed"]:
        assert KINDS[name] == "positive", name


@pytest.mark.parametrize("name", POSITIVE)
@pytest.mark.parametrize("bad", [0.0, -1.0])
def test_non_positive_is_rejected(name: str, bad: float) -> None:
    msg = _message(**{name: bad})
    assert repr(name) in msg and repr(bad) in msg and "> 0" in msg, msg


@pytest.mark.parametrize("name", field_names())
@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_is_rejected(name: str, bad: float) -> None:
    msg = _message(**{name: bad})
    assert repr(name) in msg and repr(bad) in msg and "finite" in msg, msg


@pytest.mark.parametrize("bad", ["2.84", None, True, [2.84], {"value": 2.84}])
def test_wrong_type_is_rejected(bad: object) -> None:
    msg = _message(m_A=bad)
    assert "'m_A'" in msg and repr(bad) in msg and "expected a number" in msg, msg


def test_integer_is_accepted_as_float() -> None:
    p = Params(m_A=3, phi0_deg=60)
    assert p.m_A == 3.0 and isinstance(p.m_A, float)
    assert isinstance(p.phi0_deg, float)


@pytest.mark.parametrize("phi_f", [65.0, 64.9, 0.0])
def test_push_must_run_forward(phi_f: float) -> None:
    msg = _message(phi_f_deg=phi_f)
    assert "'phi_f_deg'" in msg and repr(phi_f) in msg and "phi0_deg = 65.0" in msg, msg


def test_signed_ranges() -> None:
    msg = _message(g=-9.81)
    assert "'g'" in msg and "-9.81" in msg and ">= 0" in msg
    msg = _message(F_roll=30.0)
    assert "'F_roll'" in msg and "30.0" in msg and "<= 0" in msg
    for eta in (90.0, -90.0, 120.0):
        msg = _message(eta_deg=eta)
        assert "'eta_deg'" in msg and repr(eta) in msg and "(-90, 90)" in msg
    # Zero is admissible where the kind allows it.
    assert Params(g=0.0, F_roll=0.0, h=0.0, eta_deg=-10.0).g == 0.0


@pytest.mark.parametrize(
    ("changes", "name", "limit"),
    [
        ({"b": 0.3196}, "'b'", "b < B = 0.3196"),
        ({"B": 0.15}, "'b'", "b < B = 0.15"),
        ({"a": 0.3}, "'a'", "a < A = 0.2667"),
        ({"R1": 0.31}, "'R1'", "R1 < R2 = 0.3048"),
    ],
)
def test_geometric_consistency(changes: dict[str, float], name: str, limit: str) -> None:
    msg = _message(**changes)
    assert name in msg and limit in msg, msg


def test_unknown_keys() -> None:
    with pytest.raises(ParameterError, match=r"unknown parameter\(s\) \['mass'\]"):
        Params.from_dict({"mass": 70.0})
    with pytest.raises(ParameterError, match=r"\['foo'\]"):
        Params().replace(foo=1.0)
    with pytest.raises(ParameterError, match="expected a table"):
        Params.from_dict([1.0, 2.0])  # type: ignore[arg-type]


def test_replace_validates_again() -> None:
    assert Params().replace(speed=2.0).speed == 2.0
    with pytest.raises(ParameterError, match="'speed' = -1.0"):
        Params().replace(speed=-1.0)


def _nondefault() -> Params:
    """A valid set with every value changed from Table 1 (and awkward floats)."""
    p = Params()
    changes = {}
    for f in fields(p):
        value = getattr(p, f.name)
        changes[f.name] = value * (1.0 + 1.0 / 3.0) if value else 0.1 / 3.0
    changes["F_roll"] = -30.0 / 7.0
    changes["phi_f_deg"] = changes["phi0_deg"] + 80.0 / 3.0
    changes["eta_deg"] = -5.0 / 3.0
    return Params(**changes)


@pytest.mark.parametrize("suffix", [".toml", ".json"])
def test_round_trip(tmp_path, suffix: str) -> None:
    p = _nondefault()
    assert p != Params()
    path = tmp_path / f"p{suffix}"
    p.save(path)
    q = Params.load(path)
    assert q == p  # exact: floats are written in repr precision


def test_toml_file_carries_units(tmp_path) -> None:
    path = tmp_path / "p.toml"
    Params().save(path)
    text = path.read_text()
    for name, _, unit, _ in describe():
        assert f"# [{unit}]" in text and f"\n{name} = " in "\n" + text


def test_partial_file_takes_table_1_defaults(tmp_path) -> None:
    path = tmp_path / "p.toml"
    path.write_text("speed = 1.5\nm_C = 80\n")
    p = Params.load(path)
    assert p.speed == 1.5 and p.m_C == 80.0 and p.m_A == Params().m_A


def test_missing_file(tmp_path) -> None:
    path = tmp_path / "nope.toml"
    with pytest.raises(ParameterError, match="does not exist") as info:
        Params.load(path)
    assert str(path) in str(info.value)


@pytest.mark.parametrize(
    ("name", "text"),
    [("bad.toml", "m_A = = 3\n"), ("bad.toml", "m_A = [1,\n"), ("bad.json", '{"m_A": 3,}')],
)
def test_malformed_file(tmp_path, name: str, text: str) -> None:
    path = tmp_path / name
    path.write_text(text)
    with pytest.raises(ParameterError, match="is malformed") as info:
        Params.load(path)
    assert str(path) in str(info.value)


def test_wrong_suffix(tmp_path) -> None:
    path = tmp_path / "p.yaml"
    path.write_text("m_A: 3\n")
    with pytest.raises(ParameterError, match="neither .toml nor .json"):
        Params.load(path)
    with pytest.raises(ParameterError, match=".toml or .json"):
        Params().save(tmp_path / "p.txt")


@pytest.mark.parametrize(
    ("name", "text", "expect"),
    [
        ("u.toml", "speed = 1.0\nwheel_radius = 0.3\n", "['wheel_radius']"),
        ("t.toml", 'm_A = "heavy"\n', "'m_A' = 'heavy'"),
        ("n.json", json.dumps({"m_B": -3.45}), "'m_B' = -3.45"),
        ("s.toml", "[m_A]\nvalue = 2\n", "'m_A' = {'value': 2}"),
        ("f.json", json.dumps({"phi_f_deg": 60}), "'phi_f_deg' = 60.0"),
    ],
)
def test_bad_values_in_files(tmp_path, name: str, text: str, expect: str) -> None:
    path = tmp_path / name
    path.write_text(text)
    with pytest.raises(ParameterError) as info:
        Params.load(path)
    assert expect in str(info.value)


def test_cli_reports_bad_file_and_exits_2(tmp_path, capsys) -> None:
    path = tmp_path / "bad.toml"
    path.write_text("m_R = 0\n")
    assert cli_main(["params", "--params", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and "'m_R' = 0.0" in err and "> 0" in err


def test_cli_params_writes_a_loadable_file(tmp_path, capsys) -> None:
    out = tmp_path / "mine.json"
    assert cli_main(["params", "--out", str(out)]) == 0
    assert Params.load(out) == Params()
