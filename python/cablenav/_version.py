"""The package version: the one the wheel was built with (from project(cablenav VERSION ...))."""

try:
    from importlib.metadata import PackageNotFoundError, version

    try:
        __version__ = version("cablenav")
    except PackageNotFoundError:  # running from a source tree without an install
        __version__ = "0+unknown"
except ImportError:  # pragma: no cover - Python < 3.8
    __version__ = "0+unknown"
