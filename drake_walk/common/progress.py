"""Progress bars for long work, on a terminal only.

A bar goes to standard error when it is a terminal; piped or redirected (a test, a
campaign worker, `2> file`), there is none and nothing changes in what is computed.
"""

import sys

# A bar slower than this would only flicker.
REFRESH_INTERVAL = 0.2  # [s]


def on_terminal() -> bool:
    return sys.stderr.isatty()


def progress_bar(total: float, description: str, unit: str = "it"):
    """A tqdm bar of `total` units to standard error, or None off a terminal."""
    if not on_terminal():
        return None
    from tqdm import tqdm

    return tqdm(total=total, desc=description, unit=unit, file=sys.stderr, leave=False,
                mininterval=REFRESH_INTERVAL, dynamic_ncols=True,
                bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.1f}/{total:.1f} "
                           "{unit} [{elapsed}<{remaining}]" if unit == "s" else None)
