"""Where the package's data lives: robot descriptions, bundled scenarios and campaigns."""

from pathlib import Path

MODELS_PACKAGE_NAME = "drake_walk_models"

_PACKAGE_DIR = Path(__file__).resolve().parent.parent  # drake_walk/


def models_dir() -> Path:
    """The folder of the `drake_walk_models` package (the repository's `models/`).

    A wheel carries it inside the package (see pyproject's package-dir); a source
    checkout or an editable install has it beside the package.
    """
    for candidate in (_PACKAGE_DIR / "models", _PACKAGE_DIR.parent / "models"):
        if (candidate / "package.xml").is_file():
            return candidate
    raise FileNotFoundError(
        f"the drake_walk_models package (package.xml) is in neither "
        f"{_PACKAGE_DIR / 'models'} nor {_PACKAGE_DIR.parent / 'models'}")


def scenarios_dir() -> Path:
    """The folder of the bundled scenario files."""
    return _PACKAGE_DIR / "config" / "scenarios"


def campaigns_dir() -> Path:
    """The folder of the bundled campaign files."""
    return _PACKAGE_DIR / "config" / "campaigns"
