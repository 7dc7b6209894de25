"""ROS 2 MCAP bags without ROS: write (BagWriter), read (BagReader, read_messages), summarize
(bag_info); errors are BagError. Messages are rosbags objects with ROS field names."""
from escher_core.bag.errors import BagError
from escher_core.bag.playback import Pacer, PlaybackWindow, playback_window
from escher_core.bag.qos import make_qos, record_qos, replay_qos
from escher_core.bag.reader import BagInfo, BagReader, TopicInfo, bag_info, find_mcap, read_messages
from escher_core.bag.typestore import escher_typestore, normalize_msgtype
from escher_core.bag.writer import BagWriter

__all__ = ["BagError", "BagInfo", "BagReader", "BagWriter", "TopicInfo", "bag_info",
           "escher_typestore", "find_mcap", "make_qos", "normalize_msgtype", "Pacer", "PlaybackWindow",
           "playback_window", "read_messages", "record_qos", "replay_qos"]
