"""The one progress bar of the CLI verbs: its columns are chosen here, once.

Every long verb (``campaign run``, ``characterize``, ``optimize``, ``simulate``) draws its
rich bar from :func:`progress_bar`: label · bar · done/total · the verb's detail · elapsed ·
ETA. A verb chooses only its label, its detail text and whether the bar shows.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ._common import console

if TYPE_CHECKING:
    from rich.progress import Progress


def progress_bar(
    label: str, detail: str = "", *, show: bool = True, transient: bool = False
) -> Progress:
    """A rich ``Progress`` with the CLI's columns, writing to the CLI's stderr console.

    Parameters
    ----------
    label : the bar's name, a rich format string (``"{task.description}"`` names each task).
    detail : the verb's own text after the count, a format string over ``task.fields``
        (``"best {task.fields[best]}"``); empty for none.
    show : False draws nothing (``--no-progress``).
    transient : True clears the bar when it ends.
    """
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    return Progress(
        TextColumn(f"[bold]{label}"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn(detail),
        TimeElapsedColumn(),
        TextColumn("ETA"),
        TimeRemainingColumn(),
        console=console,
        disable=not show,
        transient=transient,
    )
