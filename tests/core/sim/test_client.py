"""PhysicsClient (sim/client.py): a world's own PyBullet connection, closed once on leaving `with`."""
import pybullet as p

from escher_core.sim.client import PhysicsClient
from escher_core.three_link.world import ThreeLinkWorld


def test_a_world_disconnects_its_client_on_leaving_with_and_closing_again_is_harmless():
    with PhysicsClient() as world:
        client = world.connect()
        other = PhysicsClient()
        other.connect()
        assert p.isConnected(client) and other.client != client
    assert world.client is None and not p.isConnected(client)
    assert p.isConnected(other.client)               # only its own
    world.close()
    other.close()
    assert other.client is None


def test_the_three_link_world_is_one():
    with ThreeLinkWorld(mu_s=0.36, mu_k=0.19) as world:
        client = world.client
        assert p.isConnected(client) and p.getNumBodies(physicsClientId=client) == 2   # arm and wall
    assert not p.isConnected(client)
