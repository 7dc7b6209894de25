"""The controller's contact records (contacts.py): friction and force limits from the config,
weights checked before any is set, the QP order, the palm-frame wrench map per mu."""
import numpy as np
import pytest

from escher_core.contact import pyramid as pyr
from escher_core.control import contacts as contact_set
from escher_core.model.names import CONTACTS


def test_a_record_per_model_contact_configured_from_the_parameters(model, config):
    contacts = contact_set.make_contacts(model, config)
    assert tuple(contacts) == CONTACTS
    assert [c.mu for c in contacts.values()] == [0.8, 0.8, 0.2, 0.2]
    assert [c.max_force for c in contacts.values()] == [2000.0, 2000.0, 150.0, 150.0]
    assert contact_set.active(contacts) == ()
    config.set("friction.left_hand", 0.35)
    config.set("limits.foot_max_force", 1500.0)
    contact_set.configure(contacts, config)
    assert contacts["left_hand"].mu == 0.35 and contacts["right_foot"].max_force == 1500.0


def test_weights_are_checked_before_any_is_set(model, config):
    contacts = contact_set.make_contacts(model, config)
    contact_set.set_weights(contacts, {"right_hand": 0.5, "left_foot": 1.0})
    assert contact_set.active(contacts) == ("left_foot", "right_hand")       # model order
    with pytest.raises(ValueError, match="must be in"):
        contact_set.set_weights(contacts, {"right_foot": 1.0, "left_hand": 1.2})
    with pytest.raises(ValueError, match="unknown contact 'right'"):
        contact_set.set_weights(contacts, {"left_foot": 0.0, "right": 1.0})
    assert [c.weight for c in contacts.values()] == [1.0, 0.0, 0.0, 0.5]     # nothing changed


def test_local_map_follows_mu(model, config):
    hand = contact_set.make_contacts(model, config)["right_hand"]
    rho = np.random.default_rng(0).uniform(0.0, 3.0, 16)
    for mu in (0.2, 0.7, 0.2):
        hand.mu = mu
        force = pyr.point_forces(rho, pyr.pyramid_basis(mu)).sum(0)
        np.testing.assert_allclose(hand.local_map()[:3] @ rho, force, atol=1e-12)
    assert np.hypot(*(hand.local_map()[:2] @ rho)) <= 0.2 * (hand.local_map()[2] @ rho) + 1e-12
