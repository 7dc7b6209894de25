"""Surface memory (issue 16; thesis chapter 6 names a memory of surfaces as future work): the fast
method's results by surface name in a small SQLite file.

    memory = SurfaceMemory(path)              # created on first use; default_path() when None
    memory.get("kitchen_table")               # Surface or None
    memory.store("kitchen_table", mu_s, mu_s_sigma, mu_k, mu_k_sigma, t)   # the combined Surface
    memory.confirm("kitchen_table", t)        # a confirmation held: counted, value unchanged
    memory.forget("kitchen_table")            # True if it was known
    memory.surfaces()                         # every Surface, by name

A new estimate of a known surface is combined with the stored one by inverse-variance weighting
when the two agree (|difference| <= CONSISTENT_SIGMAS x the combined sigma): the weighted mean and
1 / sqrt(1 / s1^2 + 1 / s2^2); when they disagree the surface has changed and the new estimate
replaces the stored one. A confirmation run (the contact held mu_s - n sigma without slip) is
counted, not combined: it measured a lower bound, not a value.
"""
from __future__ import annotations

import math
import os
import sqlite3
from dataclasses import dataclass
from pathlib import Path

CONSISTENT_SIGMAS = 3.0
SCHEMA = """CREATE TABLE IF NOT EXISTS surfaces (
    id TEXT PRIMARY KEY, mu_s REAL NOT NULL, mu_s_sigma REAL NOT NULL, mu_k REAL, mu_k_sigma REAL,
    estimates INTEGER NOT NULL, confirmations INTEGER NOT NULL, updated REAL NOT NULL)"""


@dataclass(frozen=True)
class Surface:
    id: str
    mu_s: float
    mu_s_sigma: float
    mu_k: float
    mu_k_sigma: float
    estimates: int          # estimates combined into mu_s
    confirmations: int      # confirmation runs that held
    updated: float          # s, the robot time of the last change

    def as_dict(self) -> dict:
        return dict(self.__dict__)


def default_path() -> Path:
    """The user's data directory: $XDG_DATA_HOME/escher/surfaces.sqlite (~/.local/share/...)."""
    base = os.environ.get("XDG_DATA_HOME") or str(Path.home() / ".local" / "share")
    return Path(base) / "escher" / "surfaces.sqlite"


def check_surface_id(surface_id: str) -> str:
    """A surface name: non-empty printable text without surrounding blanks, at most 100 characters."""
    if not isinstance(surface_id, str) or not surface_id or surface_id != surface_id.strip() \
            or len(surface_id) > 100 or not surface_id.isprintable():
        raise ValueError(f"surface_id {surface_id!r} is not accepted: a non-empty printable name of at most "
                         "100 characters without leading or trailing blanks")
    return surface_id


def inverse_variance(a: float, sa: float, b: float, sb: float) -> tuple[float, float]:
    """The minimum-variance combination of two independent estimates and its sigma."""
    wa, wb = 1.0 / sa ** 2, 1.0 / sb ** 2
    return (wa * a + wb * b) / (wa + wb), 1.0 / math.sqrt(wa + wb)


class SurfaceMemory:
    """The SQLite store of surfaces (module docstring); `path` '' or None: default_path()."""

    def __init__(self, path: str | os.PathLike | None = None) -> None:
        self.path = Path(path) if path else default_path()

    def _connect(self) -> sqlite3.Connection:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        db = sqlite3.connect(self.path)
        db.execute(SCHEMA)
        return db

    def get(self, surface_id: str) -> Surface | None:
        with self._connect() as db:
            row = db.execute("SELECT * FROM surfaces WHERE id = ?", (check_surface_id(surface_id),)).fetchone()
        return Surface(*row) if row else None

    def surfaces(self) -> list[Surface]:
        if not self.path.exists():
            return []
        with self._connect() as db:
            return [Surface(*row) for row in db.execute("SELECT * FROM surfaces ORDER BY id")]

    def store(self, surface_id: str, mu_s: float, mu_s_sigma: float, mu_k: float, mu_k_sigma: float,
              t: float) -> Surface:
        """A new estimate of the surface (sigma > 0 and finite): combined or replacing (module doc)."""
        if not (math.isfinite(mu_s) and mu_s > 0 and math.isfinite(mu_s_sigma) and mu_s_sigma > 0):
            raise ValueError(f"a stored estimate needs a finite mu_s > 0 and mu_s_sigma > 0, got "
                             f"{mu_s}, {mu_s_sigma}")
        old = self.get(surface_id)
        estimates, confirmations = 1, 0
        if old is not None and abs(mu_s - old.mu_s) <= CONSISTENT_SIGMAS * math.hypot(mu_s_sigma, old.mu_s_sigma):
            mu_s, mu_s_sigma = inverse_variance(old.mu_s, old.mu_s_sigma, mu_s, mu_s_sigma)
            if all(math.isfinite(x) and x > 0 for x in (old.mu_k_sigma, mu_k_sigma)):
                mu_k, mu_k_sigma = inverse_variance(old.mu_k, old.mu_k_sigma, mu_k, mu_k_sigma)
            estimates, confirmations = old.estimates + 1, old.confirmations
        surface = Surface(surface_id, mu_s, mu_s_sigma, mu_k, mu_k_sigma, estimates, confirmations, float(t))
        with self._connect() as db:
            db.execute("INSERT OR REPLACE INTO surfaces VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
                       tuple(surface.as_dict().values()))
        return surface

    def confirm(self, surface_id: str, t: float) -> Surface:
        """A confirmation run held: counted, the stored value unchanged."""
        old = self.get(surface_id)
        if old is None:
            raise ValueError(f"surface {surface_id!r} is not known: nothing to confirm")
        with self._connect() as db:
            db.execute("UPDATE surfaces SET confirmations = confirmations + 1, updated = ? WHERE id = ?",
                       (float(t), surface_id))
        return self.get(surface_id)

    def forget(self, surface_id: str) -> bool:
        """Remove the surface; whether it was known."""
        check_surface_id(surface_id)
        if not self.path.exists():
            return False
        with self._connect() as db:
            return db.execute("DELETE FROM surfaces WHERE id = ?", (surface_id,)).rowcount > 0
