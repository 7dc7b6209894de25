"""The live view: a viser scene (a web page on localhost, three.js in the browser) of the robot
from its URDF, placed link by link from the joint positions and the base estimate, with the
contact forces as arrows, the hand's friction cone, the CoM, the DCM and the support region.

Plain Python (no rclpy): the live_view node feeds it from the graph's topics. SI units: m, N;
quaternions (x, y, z, w) as ROS writes them (viser's are (w, x, y, z)).
"""
from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import viser

from escher_core.model.kinematic_tree import KinematicTree, quat_rotate
from escher_core.view.urdf_visuals import box_visuals

FORCE_SCALE = 1.0 / 800.0      # m of arrow per N (the robot's weight, 755 N, is about 0.95 m)
CONE_HEIGHT = 0.2              # m, height of the drawn friction cone
CONE_SIDES = 24
COLORS = {"force": (230, 80, 20), "cone": (40, 140, 255), "com": (20, 170, 60), "dcm": (200, 30, 160),
          "support": (20, 170, 60)}


def wxyz(quat) -> tuple[float, float, float, float]:
    """viser's (w, x, y, z) of a ROS quaternion (x, y, z, w)."""
    x, y, z, w = (float(v) for v in quat)
    return w, x, y, z


def rotation_z_to(v) -> np.ndarray:
    """The quaternion (x, y, z, w) turning +z onto the direction of v (v != 0)."""
    v = np.asarray(v, dtype=float) / np.linalg.norm(v)
    axis = np.cross([0.0, 0.0, 1.0], v)
    s, c = np.linalg.norm(axis), v[2]
    if s < 1e-9:
        return np.array([0.0, 0.0, 0.0, 1.0]) if c > 0 else np.array([1.0, 0.0, 0.0, 0.0])
    half = 0.5 * np.arctan2(s, c)
    return np.concatenate([axis / s * np.sin(half), [np.cos(half)]])


def unit_cone() -> tuple[np.ndarray, np.ndarray]:
    """Vertices and faces of a cone of height 1 and base radius 1, apex at the origin, opening along +z."""
    angles = np.linspace(0.0, 2 * np.pi, CONE_SIDES, endpoint=False)
    rim = np.stack([np.cos(angles), np.sin(angles), np.ones_like(angles)], axis=1)
    vertices = np.vstack([[0.0, 0.0, 0.0], rim])
    faces = np.array([[0, 1 + i, 1 + (i + 1) % CONE_SIDES] for i in range(CONE_SIDES)])
    return vertices, faces


class LiveScene:
    """One viser server on host:port showing one robot (its URDF text)."""

    def __init__(self, urdf_text: str, host: str = "127.0.0.1", port: int = 8080) -> None:
        self.server = viser.ViserServer(host=host, port=port, verbose=False)
        self.port = self.server.get_port()
        self.tree = KinematicTree(urdf_text)
        scene = self.server.scene
        scene.set_up_direction("+z")
        cam = self.server.initial_camera
        cam.position, cam.look_at = (2.6, -2.2, 1.6), (0.3, 0.0, 0.7)
        scene.add_grid("/ground", width=6.0, height=6.0, cell_size=0.25)
        self.links = {}
        for i, box in enumerate(box_visuals(urdf_text)):
            if box.link not in self.links:
                self.links[box.link] = scene.add_frame(f"/robot/{box.link}", show_axes=False)
            scene.add_box(f"/robot/{box.link}/visual_{i}", color=box.color, dimensions=box.size,
                          position=tuple(box.xyz), wxyz=wxyz(box.quat))
        self.arrows: dict[str, viser.LineSegmentsHandle] = {}
        vertices, faces = unit_cone()
        self.cone = scene.add_mesh_simple("/friction_cone", vertices, faces, color=COLORS["cone"], opacity=0.35,
                                          side="double", visible=False)
        self.points = {name: scene.add_icosphere(f"/{name}", radius=0.03, color=COLORS[name], visible=False)
                       for name in ("com", "dcm")}
        self.support = scene.add_line_segments("/support_region", np.zeros((1, 2, 3)), COLORS["support"],
                                               thickness=0.01, visible=False)
        self.poses: dict[str, tuple[np.ndarray, np.ndarray]] = {}

    def set_robot(self, joint_names: Sequence[str], positions: Sequence[float], base_xyz, base_quat) -> None:
        """Place every link from the joint positions (rad, by name) and the root link's pose (world)."""
        index = {n: i for i, n in enumerate(joint_names)}
        q = [positions[index[n]] if n in index else 0.0 for n in self.tree.moving_names]
        self.poses = self.tree.link_poses(q, base_xyz, base_quat)
        with self.server.atomic():
            for link, frame in self.links.items():
                xyz, quat = self.poses[link]
                frame.position, frame.wxyz = tuple(xyz), wxyz(quat)

    def in_world(self, link: str, point=(0.0, 0.0, 0.0), vector=None):
        """(point, vector) given in `link`'s frame, in world coordinates at the last set_robot
        (vector None: None); None before the first set_robot or for an unknown link."""
        pose = self.poses.get(link)
        if pose is None:
            return None
        xyz, quat = pose
        return xyz + quat_rotate(quat, point), (None if vector is None else quat_rotate(quat, vector))

    def set_force(self, name: str, origin, force) -> None:
        """An arrow for `force` (N, world) applied at `origin` (m, world), FORCE_SCALE m per N."""
        origin = np.asarray(origin, dtype=float)
        tip = origin + FORCE_SCALE * np.asarray(force, dtype=float)
        points = np.array([[origin, tip]])
        if name not in self.arrows:
            self.arrows[name] = self.server.scene.add_line_segments(f"/forces/{name}", points, COLORS["force"],
                                                                    thickness=0.015)
        else:
            self.arrows[name].points = points

    def set_friction_cone(self, apex, normal, mu: float | None) -> None:
        """The friction cone at a contact point (m, world) about its normal, half-angle atan(mu);
        None hides it."""
        if mu is None or not np.isfinite(mu) or mu <= 0:
            self.cone.visible = False
            return
        self.cone.position, self.cone.wxyz = tuple(np.asarray(apex, dtype=float)), wxyz(rotation_z_to(normal))
        self.cone.scale = (mu * CONE_HEIGHT, mu * CONE_HEIGHT, CONE_HEIGHT)
        self.cone.visible = True

    def set_point(self, name: str, xyz) -> None:
        """The CoM ("com") or the DCM ("dcm"), m, world."""
        self.points[name].position, self.points[name].visible = tuple(float(v) for v in xyz), True

    def set_support_region(self, vertices) -> None:
        """The support region's polygon (m, world; closed here), or hidden when empty."""
        vertices = np.asarray(vertices, dtype=float).reshape(-1, 3)
        if len(vertices) < 2:
            self.support.visible = False
            return
        self.support.points = np.stack([vertices, np.roll(vertices, -1, axis=0)], axis=1)
        self.support.visible = True

    def close(self) -> None:
        self.server.stop()

