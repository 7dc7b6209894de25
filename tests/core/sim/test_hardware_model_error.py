"""Model error: the perturbed URDF copy is what PyBullet simulates; the nominal file is untouched."""
from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pybullet as p
import pytest

from escher_core import paths
from escher_core.sim.hardware.model_error import perturbed_urdf
from escher_core.sim.hardware.profile import ModelErrorSpec

NOMINAL = paths.robot_description("escher.urdf")
SPEC = ModelErrorSpec(mass_std=0.03, com_std=0.005)


def _inertials(path):
    out = {}
    for link in ET.parse(path).getroot().iter("link"):
        i = link.find("inertial")
        if i is not None:
            o = i.find("origin")
            xyz = np.array([float(s) for s in (o.get("xyz") if o is not None else "0 0 0").split()])
            out[link.get("name")] = (float(i.find("mass").get("value")), xyz,
                                     float(i.find("inertia").get("ixx")))
    return out


def test_masses_and_centres_of_mass_move_by_a_few_percent_and_millimetres(tmp_path):
    before = NOMINAL.read_text()
    path, err = perturbed_urdf(NOMINAL, SPEC, seed=3, folder=tmp_path)
    assert NOMINAL.read_text() == before
    nom, per = _inertials(NOMINAL), _inertials(path)
    assert nom.keys() == per.keys() and len(nom) > 30
    factors = np.array([per[k][0] / nom[k][0] for k in nom])
    shifts = np.array([per[k][1] - nom[k][1] for k in nom])
    inertia = np.array([per[k][2] / nom[k][2] for k in nom])
    assert np.all(np.abs(factors - 1) <= 2 * SPEC.mass_std + 1e-12)      # clipped at 2 std
    assert 0.5 * SPEC.mass_std < np.std(factors) < 1.5 * SPEC.mass_std
    assert np.all(np.abs(shifts) <= 2 * SPEC.com_std + 1e-12)
    assert 0.5 * SPEC.com_std < np.std(shifts) < 1.5 * SPEC.com_std
    assert np.allclose(inertia, factors)                                 # inertia scaled with the mass
    assert err.perturbed_mass == pytest.approx(sum(v[0] for v in per.values()))
    assert err.nominal_mass == pytest.approx(77.0, abs=0.01)


def test_the_same_seed_gives_the_same_robot_and_another_seed_another(tmp_path):
    a, _ = perturbed_urdf(NOMINAL, SPEC, seed=3, folder=tmp_path)
    b, _ = perturbed_urdf(NOMINAL, SPEC, seed=3, folder=tmp_path / "other")
    c, _ = perturbed_urdf(NOMINAL, SPEC, seed=4, folder=tmp_path)
    assert a.read_text() == b.read_text()
    assert a != c and a.read_text() != c.read_text()


def test_pybullet_and_pinocchio_load_the_perturbed_inertia(tmp_path):
    path, err = perturbed_urdf(NOMINAL, SPEC, seed=5, folder=tmp_path)
    per = _inertials(path)
    c = p.connect(p.DIRECT)
    try:
        body = p.loadURDF(str(path), flags=p.URDF_USE_INERTIA_FROM_FILE, physicsClientId=c)
        base = p.getDynamicsInfo(body, -1, physicsClientId=c)
        assert base[0] == pytest.approx(per["pelvis"][0])
        assert np.allclose(base[3], per["pelvis"][1])        # the inertial origin, link frame
        names = {p.getJointInfo(body, j, physicsClientId=c)[12].decode(): j
                 for j in range(p.getNumJoints(body, physicsClientId=c))}
        for link in ("l_foot", "r_hand", "torso"):
            if link in names:
                info = p.getDynamicsInfo(body, names[link], physicsClientId=c)
                assert info[0] == pytest.approx(per[link][0])
    finally:
        p.disconnect(c)
    model = pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())
    assert pin.computeTotalMass(model) == pytest.approx(err.perturbed_mass)


def test_a_negative_seed_is_refused(tmp_path):
    with pytest.raises(ValueError, match="seed"):
        perturbed_urdf(NOMINAL, SPEC, seed=-1, folder=tmp_path)
