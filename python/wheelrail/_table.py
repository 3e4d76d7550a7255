"""Table: a 2-D float64 numpy array with named columns."""

from __future__ import annotations

from typing import Any, Iterable, Sequence

import numpy as np

__all__ = ["Table"]


class Table:
    """A 2-D ``float64`` array with a name for each column.

    ``table["v1"]`` (or ``table.v1``) is one column as a 1-D array view, ``table.array`` the
    whole ``(rows, columns)`` array, and ``np.asarray(table)`` works wherever numpy takes an
    array. ``to_dataframe()`` gives a pandas DataFrame when pandas is installed.

    >>> import numpy as np
    >>> t = Table(np.array([[0.0, 1.0], [0.5, 2.0]]), ("t", "x1"))
    >>> t.columns
    ('t', 'x1')
    >>> t["x1"]
    array([1., 2.])
    >>> t.shape, len(t)
    ((2, 2), 2)
    >>> float(t.t.sum())
    0.5
    """

    __slots__ = ("array", "columns")

    array: np.ndarray
    columns: tuple[str, ...]

    def __init__(self, array: Any, columns: Sequence[str]) -> None:
        arr = np.asarray(array, dtype=np.float64)
        columns = tuple(columns)
        if arr.ndim != 2 or arr.shape[1] != len(columns):
            raise ValueError(
                f"a table of {len(columns)} columns needs an array of shape (rows, "
                f"{len(columns)}), got {arr.shape}"
            )
        object.__setattr__(self, "array", arr)
        object.__setattr__(self, "columns", columns)

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError("a Table is read-only; copy its array to change it")

    @property
    def shape(self) -> tuple[int, int]:
        """``(rows, columns)``."""
        return self.array.shape  # type: ignore[return-value]

    def __len__(self) -> int:
        return self.array.shape[0]

    def __getitem__(self, key: Any) -> np.ndarray:
        """A column by name, or rows by index or slice (as a plain array)."""
        if isinstance(key, str):
            return self.array[:, self._index(key)]
        return self.array[key]

    def __getattr__(self, name: str) -> np.ndarray:
        if name.startswith("_") or name not in self.columns:
            raise AttributeError(
                f"Table has no attribute or column `{name}`; columns: {', '.join(self.columns)}"
            )
        return self.array[:, self.columns.index(name)]

    def __dir__(self) -> Iterable[str]:
        return list(super().__dir__()) + list(self.columns)

    def __array__(self, dtype: Any = None, copy: Any = None) -> np.ndarray:
        if dtype is None and not copy:
            return self.array
        return np.array(self.array, dtype=dtype, copy=True)

    def __eq__(self, other: object) -> bool:
        return (
            isinstance(other, Table)
            and self.columns == other.columns
            and np.array_equal(self.array, other.array, equal_nan=True)
        )

    __hash__ = None  # type: ignore[assignment]

    def _index(self, name: str) -> int:
        try:
            return self.columns.index(name)
        except ValueError:
            raise KeyError(
                f"unknown column `{name}`; columns: {', '.join(self.columns)}"
            ) from None

    def to_dataframe(self) -> Any:
        """The table as a pandas DataFrame (needs pandas: ``pip install pandas``).

        >>> import numpy as np
        >>> df = Table(np.eye(2), ("a", "b")).to_dataframe()
        >>> list(df.columns)
        ['a', 'b']
        """
        pd = _pandas()
        return pd.DataFrame(self.array, columns=list(self.columns))

    def __repr__(self) -> str:
        return f"Table({len(self)} rows × {len(self.columns)} columns: {', '.join(self.columns)})"


def _pandas() -> Any:
    try:
        import pandas as pd
    except ImportError:
        raise ImportError(
            "to_dataframe() needs pandas, an optional dependency: pip install pandas"
        ) from None
    return pd
