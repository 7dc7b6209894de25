"""Every topic and service name of the graph, written once (design.md, "Graph").

Names are relative (no leading slash), so a whole graph runs under a namespace: a node in `/r1`
resolves "joint_states" to "/r1/joint_states". A node's own topics are under its node name
("motion_manager/state" is the motion manager's private "~/state"); other nodes, the client, the
bag tools and the tests use the same constant. `/clock` is absolute, as rclpy's time source is.

Bags store resolved (absolute) names: `absolute(JOINT_STATES)` is "/joint_states".
"""
from __future__ import annotations

# node names
COMMS_MANAGER = "comms_manager"
MOMENTUM_CONTROLLER = "momentum_controller"
MOTION_MANAGER = "motion_manager"
FRICTION_ESTIMATOR = "friction_estimator"
STATE_ESTIMATOR = "state_estimator"
BAG_RECORDER = "bag_recorder"
BAG_PLAYER = "bag_player"
ROBOT_STATE_PUBLISHER = "robot_state_publisher"
LIVE_VIEW = "live_view"

CLOCK = "/clock"
# every rclpy node publishes its parameter changes here (absolute, as rclpy's publisher is)
PARAMETER_EVENTS = "/parameter_events"

# sensors (comms manager: what ESCHER's hardware publishes)
JOINT_STATES = "joint_states"
ANKLE_FT = {"left_foot": "left_ankle_ft/wrench", "right_foot": "right_ankle_ft/wrench"}
LEFT_ANKLE_FT = ANKLE_FT["left_foot"]
RIGHT_ANKLE_FT = ANKLE_FT["right_foot"]
IMU = "pelvis_imu/imu"
# the floating-base estimate
ODOMETRY = "pelvis/odom"

# the robot model and its frames (robot_state_publisher), as ROS 2's own robot_state_publisher names them
ROBOT_DESCRIPTION = "robot_description"
TF = "tf"
TF_STATIC = "tf_static"

# comms manager
EFFORT_COMMANDS = f"{COMMS_MANAGER}/effort_commands"
APPLY_WRENCH = f"{COMMS_MANAGER}/apply_wrench"
SET_JOINT_HOLD = f"{COMMS_MANAGER}/set_joint_hold"
INJECT_FAULT = f"{COMMS_MANAGER}/inject_fault"      # service: a sensor fault or the box moved/removed

# ground truth: tests, plots and a command's own report only; no node may subscribe
GROUND_TRUTH = "ground_truth"
GROUND_TRUTH_COM = f"{GROUND_TRUTH}/com"
GROUND_TRUTH_ODOMETRY = f"{GROUND_TRUTH}/{ODOMETRY}"   # the simulator's true floating base


def ground_truth_hand(hand: str, quantity: str) -> str:
    """"ground_truth/<hand>/<quantity>" (quantity: wrench, slip_velocity, sliding, pose)."""
    return f"{GROUND_TRUTH}/{hand}/{quantity}"


# motion manager
MOTION_STATE = f"{MOTION_MANAGER}/state"
SET_BEHAVIOR = f"{MOTION_MANAGER}/set_behavior"
SET_CONTACT = f"{MOTION_MANAGER}/set_contact"
CONTACT_SET = f"{MOTION_MANAGER}/contact_set"
MOTION_HAND_WRENCH = f"{MOTION_MANAGER}/hand_wrench"
HAND_TASK_WEIGHTS = f"{MOTION_MANAGER}/hand_task_weights"
CONTROLLER_ACTIVE = f"{MOTION_MANAGER}/controller_active"
SUSPEND_SLIP_SAFEGUARD = f"{MOTION_MANAGER}/suspend_slip_safeguard"
WALK_TO = f"{MOTION_MANAGER}/walk_to"                    # service: walk to a pose of the stance frame
FOOTSTEPS = f"{MOTION_MANAGER}/footsteps"                # service: step an explicit footstep list
FOOTSTEP_PLAN = f"{MOTION_MANAGER}/footstep_plan"        # the walk the controller runs
HAND_POSE_TARGET = f"{MOTION_MANAGER}/hand_pose_target"  # user -> motion manager (Cartesian teleop)
LOOK_AT = f"{MOTION_MANAGER}/look_at"                    # user -> motion manager (Look)
HAND_POSE = f"{MOTION_MANAGER}/hand_pose"                # motion manager -> controller (hand pose task)
LOOK_TARGET = f"{MOTION_MANAGER}/look_target"            # motion manager -> controller (look task)
POSTURE_COMMAND = f"{MOTION_MANAGER}/posture"            # motion manager -> controller (Freeze, Soft Stop)
SUPPORT_REGION = f"{MOTION_MANAGER}/support_region"

# momentum controller
CONTROLLER_STATUS = f"{MOMENTUM_CONTROLLER}/status"
POSTURE_TARGET = f"{MOMENTUM_CONTROLLER}/posture_target"
COM_TARGET = f"{MOMENTUM_CONTROLLER}/com_target"
WALK_STATUS = f"{MOMENTUM_CONTROLLER}/walk_status"

# friction estimator
ESTIMATE = f"{FRICTION_ESTIMATOR}/estimate"
ESTIMATOR_HAND_WRENCH = f"{FRICTION_ESTIMATOR}/hand_wrench"
ESTIMATE_PROGRESS = f"{FRICTION_ESTIMATOR}/progress"
ESTIMATE_RESULT = f"{FRICTION_ESTIMATOR}/result"
CANCEL_ESTIMATE = f"{FRICTION_ESTIMATOR}/cancel"

# bag player
PLAYER_RESUME = f"{BAG_PLAYER}/resume"
PLAYER_PAUSE = f"{BAG_PLAYER}/pause"

# the sensor topics every estimator of the robot's state reads (the friction estimator's tick)
SENSORS = (JOINT_STATES, ODOMETRY, LEFT_ANKLE_FT, RIGHT_ANKLE_FT, IMU)
# what the bag recorder keeps by default (`escher launch --record`): a run, re-estimable offline
RECORDED = (*SENSORS, EFFORT_COMMANDS, MOTION_STATE, CONTROLLER_STATUS, ESTIMATE_PROGRESS, ESTIMATE_RESULT,
            ROBOT_DESCRIPTION, TF, TF_STATIC, f"{GROUND_TRUTH}/*")


def get_parameters(node: str) -> str:
    """The GetParameters service every rclpy node offers, e.g. "momentum_controller/get_parameters"."""
    return f"{node}/get_parameters"


def set_parameters(node: str) -> str:
    """The SetParameters service every rclpy node offers."""
    return f"{node}/set_parameters"


def private(node: str, name: str) -> str:
    """The node-relative form of a node's own name: private(MOTION_MANAGER, MOTION_STATE) is
    "~/state" (what the owning node passes to rclpy)."""
    prefix = node + "/"
    if not name.startswith(prefix):
        raise ValueError(f"{name!r} is not a name of node {node!r}")
    return "~/" + name[len(prefix):]


def check_namespace(namespace: str) -> str:
    """A graph namespace as ROS resolves it: "" (the root) or "/r1" (from "r1" or "/r1"); ValueError
    saying what is accepted otherwise."""
    ns = "/" + namespace.strip("/") if namespace.strip("/") else ""
    parts = ns.split("/")[1:]
    if not all(p and (p[0].isalpha() or p[0] == "_") and all(c.isalnum() or c == "_" for c in p) for p in parts):
        raise ValueError(f"namespace {namespace!r} is not accepted: tokens of letters, digits and _ "
                         "separated by /, none starting with a digit (e.g. r1 or /lab/r1)")
    return ns


def clock(namespace: str = "") -> str:
    """The clock topic of a graph in `namespace`: /clock in the root, /r1/clock under /r1 (every
    node of a namespaced graph is started with `-r /clock:=<this>`)."""
    return absolute(CLOCK[1:], check_namespace(namespace))


def absolute(name: str, namespace: str = "") -> str:
    """The resolved name of a relative one in `namespace` ("" or "/r1"): how a bag stores it."""
    if name.startswith("/"):
        return name
    ns = namespace.rstrip("/")
    return f"{ns}/{name}" if ns else f"/{name}"
