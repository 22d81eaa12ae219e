"""Runs as ROS 2 bags: rosbag2's MCAP layout written, rosbag2 MCAP and sqlite3 read."""

from adverbnav.record.bag import BagMessage, BagWriter, read_bag

__all__ = ["BagMessage", "BagWriter", "read_bag"]
