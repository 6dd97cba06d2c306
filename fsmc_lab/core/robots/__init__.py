"""Robot models: PUMA 560 subsets built in Pinocchio from standard DH (docs/robots.md#the-three-robots)."""

from fsmc_lab.core.robots.robot import ROBOTS, Robot, RobotSpec, load_robot

__all__ = ["ROBOTS", "Robot", "RobotSpec", "load_robot"]
