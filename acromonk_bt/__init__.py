"""acromonk_bt: behaviour trees that make the AcroMonk brachiate."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("acromonk_bt")
except PackageNotFoundError:  # running from a checkout that was never installed
    __version__ = "0.0.0+checkout"
