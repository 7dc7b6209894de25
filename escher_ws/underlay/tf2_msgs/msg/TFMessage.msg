# A set of transforms between frames (tf2's /tf and /tf_static): each child_frame_id in its
# header.frame_id's frame, at header.stamp.
geometry_msgs/TransformStamped[] transforms
