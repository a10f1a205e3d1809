"""A study's table: one CSV row per finished point, appended whole, flushed and fsynced at
once, so an interrupted study resumes where it stopped (docs/studies.md, section The table)."""
from __future__ import annotations

import csv
import datetime as _dt
import io
import math
import os
from pathlib import Path

import numpy as np


def fmt(v, exact: bool = True) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return "1" if v else "0"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        if math.isnan(v):
            return ""
        return repr(float(v)) if exact else f"{float(v):.10g}"
    return " ".join(str(v).split())  # one line, no stray separators of lines


class Table:
    """The study's CSV table. Rows are only appended, each written whole and fsynced; a trailing
    line without its newline (a write cut short) is not a finished row and is cut off on open."""

    def __init__(self, path: Path, columns: list[str]):
        self.path = path
        self.columns = columns
        self.done: dict[str, dict] = {}
        self.dropped_partial = False
        self.exact = {c for c in columns if "." in c}  # parameters exactly, results to 10 digits
        path.parent.mkdir(parents=True, exist_ok=True)
        self.f = open(path, "a+b")
        try:
            import fcntl

            fcntl.flock(self.f.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except ImportError:
            pass
        except OSError:
            self.f.close()
            raise SystemExit(f"sweep: another sweep is writing {path}")
        self.f.seek(0)
        data = self.f.read()
        if data and not data.endswith(b"\n"):
            cut = data.rfind(b"\n") + 1
            self.f.truncate(cut)
            data = data[:cut]
            self.dropped_partial = True
        if not data:
            self._write(columns)
            return
        rows = list(csv.reader(io.StringIO(data.decode())))
        if rows[0] != columns:
            self.f.close()
            raise SystemExit(f"sweep: {path} holds a table with other columns (another study?): "
                             f"give another output (--out), or move that file away")
        for r in rows[1:]:
            if len(r) == len(columns):
                self.done[r[0]] = dict(zip(columns, r))

    def _write(self, values: list[str]):
        buf = io.StringIO()
        csv.writer(buf, lineterminator="\n").writerow(values)
        self.f.seek(0, os.SEEK_END)
        self.f.write(buf.getvalue().encode())
        self.f.flush()
        os.fsync(self.f.fileno())

    def append(self, row: dict):
        row = dict(row, finished_at=_dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"))
        self._write([fmt(row.get(c), exact=c in self.exact) for c in self.columns])
        self.done[row["point_id"]] = row

    def close(self):
        self.f.close()


def read_table(path: Path | str) -> list[dict]:
    """The finished rows of a table (as strings), ignoring a trailing partial line."""
    data = Path(path).read_text()
    if data and not data.endswith("\n"):
        data = data[: data.rfind("\n") + 1]
    rows = list(csv.reader(io.StringIO(data)))
    if not rows:
        return []
    head = rows[0]
    return [dict(zip(head, r)) for r in rows[1:] if len(r) == len(head)]


