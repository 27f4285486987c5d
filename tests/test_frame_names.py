# Tests of the message for a frame name a plant does not have: the frames there are, closest first.
"""Tests of :mod:`drake_manip.robots.frame_names`.

Expected values: the frame names read from the plant itself, and the closest
match of a misspelt name chosen by :func:`difflib.get_close_matches`.
"""

import difflib
import re
from pathlib import Path

import pytest
from pydrake.multibody.tree import FrameIndex

from drake_manip.control.task_space import OperationalTask
from drake_manip.robots import frame_pose, make_plant
from drake_manip.robots.frame_names import find_frame, frame_names, frame_not_found_message
from drake_manip.robots.user_robot import make_user_plant

SDF = Path(__file__).parent / "data" / "vendor_arm" / "sdf" / "two_link.sdf"


def test_a_wrong_task_frame_lists_the_plants_frames_closest_first():
    plant, _ = make_plant("iiwa14")
    names = {plant.get_frame(FrameIndex(i)).name() for i in range(plant.num_frames())}
    with pytest.raises(ValueError) as raised:
        OperationalTask.pose(frame="end_efector").find_frame(plant)
    message = str(raised.value)
    assert message.startswith("task.frame 'end_efector' is not a frame of the plant; its frames, closest first: "
                              "'end_effector', ")
    assert f"and {len(names) - 12} more" in message
    listed = re.findall(r"'([^']*)'", message.split("closest first: ")[1])
    assert len(listed) == 12 and set(listed) <= names
    # The links come before the frames Drake makes for the joints.
    assert listed[1:9] == [f"iiwa_link_{i}" for i in range(8)]


def test_frame_pose_and_user_robot_frames_name_the_closest_frames():
    plant, _ = make_plant("iiwa14")
    with pytest.raises(ValueError, match="frame_pose.frame 'iiwa_link7' is not a frame of the plant; its frames, "
                                         "closest first: 'iiwa_link_7'"):
        frame_pose(plant, [0.0] * 7, frame="iiwa_link7")
    user, robot = make_user_plant(SDF)
    names = frame_names(user, robot.instance)
    expected = difflib.get_close_matches("lnk1", names, n=5, cutoff=0.4)
    assert expected[0] == "link1"
    message = frame_not_found_message(user, "frame", "lnk1", robot.instance, where="in robot 'gazebo_two_link'")
    assert message.startswith("frame 'lnk1' is not in robot 'gazebo_two_link'; its frames, closest first: "
                              + ", ".join(repr(n) for n in expected))
    assert sorted(re.findall(r"'([^']*)'", message.split("closest first: ")[1])) == sorted(names)
    with pytest.raises(ValueError, match="frame 'lnk1' is not in robot 'gazebo_two_link'"):
        robot.frame(user, "lnk1")
    assert robot.frame(user, "link1").name() == "link1"


def test_find_frame_without_a_close_match_and_with_a_wrong_type():
    plant, _ = make_plant("two_link_arm")
    with pytest.raises(ValueError, match=r"frame 'zzzz' is not a frame of the plant; its frames are 'base', "):
        find_frame(plant, "zzzz")
    with pytest.raises(ValueError, match="task.frame must be a frame name"):
        find_frame(plant, 3, name="task.frame")
    assert find_frame(plant, "end_effector").name() == "end_effector"
