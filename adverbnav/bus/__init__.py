"""adverbnav on a robot's ROS 2 graph over DDS (no ROS installation needed).

types    ROS 2 message types as rosbags objects and as Cyclone DDS samples (wire names)
dds      a loopback-safe ROS 2-compatible node: participant, QoS, publish / subscribe
convert  navigator values <-> ROS 2 messages
safety   watchdog and freshness gate
pilot    the navigator fed by messages (shared by drive and replay)
drive    `adverbnav drive --bus ros2`
robot    `adverbnav sim serve --bus ros2`
replay   `adverbnav replay BAG`
"""
