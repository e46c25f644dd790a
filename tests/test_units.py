"""Unit conversion at the workbook boundary. Expected values are exact definitions:
1 psi = 6894.757293168 Pa (NIST SP 811: 1 lbf/in^2), 1 in = 0.0254 m, 1 cSt = 1e-6 m^2/s,
1 US gal = 3.785411784e-3 m^3, 0 degC = 273.15 K, 1 lb = 0.45359237 kg."""

import math

import pytest

from bopreport.units import UnitError, from_si, to_si

PSI = 6894.757293168361
LB = 0.45359237
GAL = 3.785411784e-3


@pytest.mark.parametrize(
    ("value", "unit", "dimension", "expected"),
    [
        (1500, "psi", "pressure", 1500 * PSI),
        (1500, "psig", "pressure", 1500 * PSI),
        (100, "bar", "pressure", 1.0e7),
        (10.342, "MPa", "pressure", 10.342e6),
        (135, "ksi", "pressure", 135e3 * PSI),
        (5.5, "in", "length", 5.5 * 0.0254),
        (25.4, "mm", "length", 0.0254),
        (1, "ft", "length", 0.3048),
        (17.7, "cSt", "kinematic_viscosity", 17.7e-6),
        (17.7, "mm^2/s", "kinematic_viscosity", 17.7e-6),
        (11, "gal", "volume", 11 * GAL),
        (40, "L", "volume", 0.040),
        (1, "bbl", "volume", 42 * GAL),
        (20, "degC", "temperature", 293.15),
        (293.15, "K", "temperature", 293.15),
        (68, "degF", "temperature", 293.15),
        (10, "ppg", "density", 10 * LB / GAL),
        (0.854, "SG", "density", 854.0),
        (0.854, "g/cm^3", "density", 854.0),
        (21.9, "ppf", "linear_density", 21.9 * LB / 0.3048),
        (21.9, "lb/ft", "linear_density", 21.9 * LB / 0.3048),
        (5, "kN", "force", 5000.0),
        (30, "cP", "dynamic_viscosity", 0.030),
        (1, "N s/m", "damping", 1.0),
        (0.5, "-", "dimensionless", 0.5),
        (50, "%", "dimensionless", 0.5),
    ],
)
def test_to_si(value, unit, dimension, expected):
    assert to_si(value, unit, dimension) == pytest.approx(expected, rel=1e-12)


def test_wrong_dimension_is_named():
    with pytest.raises(UnitError, match="unit 'kg' is not a pressure"):
        to_si(1.0, "kg", "pressure")


def test_unknown_unit():
    with pytest.raises(UnitError, match="not a unit"):
        to_si(1.0, "blorbs", "length")


def test_missing_unit():
    with pytest.raises(UnitError, match="unit missing"):
        to_si(1.0, "", "pressure")


def test_round_trip():
    si = to_si(1500, "psi", "pressure")
    assert from_si(si, "psi", "pressure") == pytest.approx(1500, rel=1e-12)
    assert from_si(293.15, "degC", "temperature") == pytest.approx(20.0, abs=1e-9)


def test_non_finite_rejected():
    with pytest.raises(UnitError):
        to_si(math.inf, "psi", "pressure")


# ----------------------------------------------------------------- data-sheet spellings
# Capitals and mixed case of a unit that no other unit of the dimension is spelled as are
# read as that unit; 1 lb/in^2 is 1 lbf/in^2 = 1 psi; lbm is the pound (0.45359237 kg).


@pytest.mark.parametrize(
    ("value", "unit", "dimension", "expected"),
    [
        (1500, "PSI", "pressure", 1500 * PSI),
        (1500, "Psi", "pressure", 1500 * PSI),
        (1500, "PSIG", "pressure", 1500 * PSI),
        (100, "BAR", "pressure", 1.0e7),
        (100, "KPA", "pressure", 1.0e5),
        (135, "KSI", "pressure", 135e3 * PSI),
        (5.5, "IN", "length", 5.5 * 0.0254),
        (1, "FT", "length", 0.3048),
        (11, "GAL", "volume", 11 * GAL),
        (5, "KN", "force", 5000.0),
        (1000, "LBF", "force", 1000 * LB * 9.80665),
        (1000, "lb", "force", 1000 * LB * 9.80665),  # a force in lb is in lbf
        (10, "PPG", "density", 10 * LB / GAL),
        (10, "lbm/gal", "density", 10 * LB / GAL),
        (21.9, "lbm/ft", "linear_density", 21.9 * LB / 0.3048),
        (1500, "lb/in^2", "pressure", 1500 * PSI),
        (68, "DEGF", "temperature", 293.15),
        (30, "S", "time", 30.0),  # S siemens is no time: the second
    ],
)
def test_data_sheet_spellings(value, unit, dimension, expected):
    assert to_si(value, unit, dimension) == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize(
    ("value", "unit", "expected_pa"),
    [
        # gauge = absolute - 14.696 psi; 14.696 psi absolute is 0 gauge
        (14.696, "psia", 0.0),
        (1514.696, "psia", 1500 * PSI),
        (1514.696, "PSIA", 1500 * PSI),
        (1514.696, "psi(a)", 1500 * PSI),
        # gauge = absolute - 1.01325 bar
        (1.01325, "bara", 0.0),
        (101.01325, "bara", 1.0e7),
        (101.01325, "bar(a)", 1.0e7),
    ],
)
def test_absolute_pressure_is_read_as_gauge(value, unit, expected_pa):
    assert to_si(value, unit, "pressure") == pytest.approx(expected_pa, abs=1e-6)


@pytest.mark.parametrize(
    ("unit", "dimension", "told"),
    [
        ("MPA", "pressure", "'MPa' (megapascal) or 'mPa' (millipascal)"),
        ("mpa", "pressure", "'MPa' (megapascal) or 'mPa' (millipascal)"),
        ("Mpa", "pressure", "'MPa' (megapascal) or 'mPa' (millipascal)"),
        ("MPA S", "dynamic_viscosity", "'MPa' (megapascal) or 'mPa' (millipascal)"),
        ("M", "length", "'m' (metre)"),
        ("MM", "length", "'mm' (millimetre)"),
        ("Mm", "length", "'mm' (millimetre)"),  # pint: the megametre
        ("ML", "volume", "(millilitre)"),  # pint: the megalitre
        ("MS", "time", "'ms' (millisecond)"),
        ("k", "temperature", "'K' (kelvin)"),
    ],
)
def test_case_that_changes_the_unit_is_refused_with_both(unit, dimension, told):
    """Where case alone tells two units apart (factors of 1e9, 1e6, 1e3 between them),
    no case-folding: the error names the spellings that are read."""
    with pytest.raises(UnitError, match="ambiguous in case") as err:
        to_si(1.0, unit, dimension)
    assert told in str(err.value)


def test_exact_spellings_of_the_ambiguous_pairs_still_read():
    assert to_si(1.0, "MPa", "pressure") == pytest.approx(1.0e6)
    assert to_si(1.0, "mPa s", "dynamic_viscosity") == pytest.approx(1.0e-3)
    assert to_si(1.0, "m", "length") == 1.0
    assert to_si(1.0, "mm", "length") == pytest.approx(1.0e-3)
    assert to_si(1.0, "mL", "volume") == pytest.approx(1.0e-6)
    assert to_si(1.0, "MN", "force") == pytest.approx(1.0e6)
    assert to_si(293.15, "K", "temperature") == pytest.approx(293.15)


def test_typo_gets_the_nearest_unit():
    with pytest.raises(UnitError, match="did you mean 'psi'"):
        to_si(1.0, "pis", "pressure")
    with pytest.raises(UnitError, match="did you mean 'bar'"):
        to_si(1.0, "bbar", "pressure")


def test_wrong_dimension_names_units_of_the_right_one():
    with pytest.raises(UnitError, match=r"not a pressure unit \(such as Pa, kPa, MPa, bar\)"):
        to_si(1.0, "ft", "pressure")


def test_absolute_unit_only_on_its_own():
    with pytest.raises(UnitError):
        to_si(1.0, "psia/s", "pressure")
