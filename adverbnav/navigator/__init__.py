"""The navigator: follows a Plan leg by leg from camera frames and measurements.

    executive.py   Navigator: the leg state machine (Status) and the wiring of the parts
    settings.py    NavigatorSettings
    estimate.py    state and traction from the MHE (the model where it fails), grid aim
    queries.py     what the segmenter is asked on a leg
    goal.py        ray fans, fork choice, arc path on the bird's-eye grid (pure)
    heading.py     the goal direction this frame, the old leg's terrain until the new one shows
    turns.py       the leg's said turn at the next fork
    speed.py       the speed cap policy (pure)
    landmarks.py   sighting and placing the landmark that ends a leg; the later legs' landmarks

It sees only what a robot would (``adverbnav.messages``) and never imports the simulator.
"""

from adverbnav.messages import Command, EventKind, NavEvent, NavStep, Status
from adverbnav.navigator.executive import Navigator, NavigatorSettings
from adverbnav.navigator.goal import GoalSettings
from adverbnav.navigator.landmarks import LandmarkTracker, TrackSettings
from adverbnav.navigator.queries import GENERIC_TERRAIN, OTHER
from adverbnav.navigator.speed import SpeedSettings

__all__ = [
    "GENERIC_TERRAIN",
    "OTHER",
    "Command",
    "EventKind",
    "GoalSettings",
    "LandmarkTracker",
    "NavEvent",
    "NavStep",
    "Navigator",
    "NavigatorSettings",
    "SpeedSettings",
    "Status",
    "TrackSettings",
]
