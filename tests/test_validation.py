"""Every row of the validation report (boat_gym.validation), in its quick form,
with the report's own tolerance."""

import math

import pytest

from boat_gym import validation


@pytest.mark.parametrize("name", sorted(validation.CHECKS))
def test_validation_check(name):
    rows = validation.CHECKS[name](True)
    assert rows, name
    for r in rows:
        if r.kind == "plausibility":
            # measured against ship criteria, reported rather than required: the
            # manoeuvre itself must have completed with a finite figure
            assert math.isfinite(r.measured) and r.measured >= 0, r
        else:
            assert r.passed, (
                f"{r.name}: {r.quantity}: expected {r.expected}, measured {r.measured}, "
                f"tolerance {r.tolerance_text()}"
            )


def test_check_verdicts():
    c = validation.Check("x", "q", 2.0, 2.1, 0.06)
    assert c.passed and c.verdict == "pass"
    assert not validation.Check("x", "q", 2.0, 2.2, 0.06).passed
    assert validation.Check("x", "q", 1.0, 0.5, 0, "max").passed
    assert not validation.Check("x", "q", 1.0, 1.5, 0, "max").passed
    assert not validation.Check("x", "q", 1.0, float("nan"), 0.5).passed
    assert "| x |" in validation.markdown_table([c])
    with pytest.raises(ValueError, match="unknown check"):
        validation.run(["nope"])
