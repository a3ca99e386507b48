"""acromonk_bt: behaviour trees that make the AcroMonk brachiate."""


def __getattr__(name: str) -> str:
    """``__version__``, read from the installed metadata on first use: importlib.metadata
    costs ~50 ms of start-up that ``acromonk --help`` does not need."""
    if name != "__version__":
        raise AttributeError(f"module 'acromonk_bt' has no attribute {name!r}")
    from importlib.metadata import PackageNotFoundError, version

    try:
        found = version("acromonk_bt")
    except PackageNotFoundError:  # running from a checkout that was never installed
        found = "0.0.0+checkout"
    globals()["__version__"] = found
    return found
