"""Helpers of the command-line tests: a script's usage error, the shipped model."""

import pytest

from train.common import DEFAULT_MODEL_DIR


def usage_error(main, argv, capsys) -> str:
    """``main(argv)``'s usage error: exit status 2, no traceback; its stderr."""
    with pytest.raises(SystemExit) as exc:
        main(argv)
    err = capsys.readouterr().err
    assert exc.value.code == 2, err
    assert "usage:" in err and "error:" in err and "Traceback" not in err
    return err


def require_shipped_model() -> None:
    """Skip unless the shipped Waypoint policy is present."""
    if not (DEFAULT_MODEL_DIR / "model.zip").is_file():
        pytest.skip("no shipped model under models/waypoint")
