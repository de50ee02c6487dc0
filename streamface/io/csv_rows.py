"""A CSV file written row by row, each row flushed, so an interrupted run keeps every row."""
from __future__ import annotations

from pathlib import Path

from streamface.errors import StreamfaceError


class RowWriter:
    """A CSV file written one flushed row at a time.

    Parameters
    ----------
    path : str or Path
        The file to create (a `StreamfaceError` if it cannot be).
    header : list of str
        The column names, written as the first line.
    """

    def __init__(self, path: str | Path, header: list[str]):
        self.path = Path(path)
        if not self.path.parent.exists():
            raise StreamfaceError(f"cannot write {self.path}: folder {self.path.parent} does not exist")
        try:
            self._f = open(self.path, "w", newline="", buffering=1)
        except OSError as e:
            raise StreamfaceError(f"cannot write {self.path}: {e.strerror}") from None
        self._f.write(",".join(header) + "\n")
        self.rows = 0

    def write_cells(self, cells: list[str]) -> None:
        """Write one row of already formatted cells and flush it to disk."""
        self._f.write(",".join(cells) + "\n")
        self._f.flush()
        self.rows += 1

    def close(self) -> None:
        """Close the file; closing twice is harmless."""
        if not self._f.closed:
            self._f.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()
