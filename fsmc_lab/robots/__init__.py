"""Robot models: PUMA 560 subsets built in Pinocchio from standard DH (SPEC §2)."""

from fsmc_lab.robots.robot import ROBOTS, Robot, RobotSpec, load_robot

__all__ = ["ROBOTS", "Robot", "RobotSpec", "load_robot"]
