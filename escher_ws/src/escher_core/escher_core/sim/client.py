"""The PyBullet connection a simulated world owns (EscherWorld, ThreeLinkWorld): opened by the
world's constructor, closed by close() or on leaving a `with` block."""
from __future__ import annotations

import pybullet as p


class PhysicsClient:
    """Base of a world in its own PyBullet physics client (`self.client`, the client id)."""

    client: int | None = None

    def connect(self, gui: bool = False) -> int:
        """Open the client: a window with gui, else DIRECT (no display); its id."""
        self.client = p.connect(p.GUI if gui else p.DIRECT)
        return self.client

    def close(self) -> None:
        """Disconnect the PyBullet client (the world is unusable afterwards); again is a no-op."""
        if self.client is not None and p.isConnected(self.client):
            p.disconnect(self.client)
        self.client = None

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()
