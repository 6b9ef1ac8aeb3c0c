"""seamujoco: offshore crane lifts through the splash zone, MuJoCo multibody dynamics driven
by one shared, fingerprinted sea environment."""

from seamujoco.environment import Environment
from seamujoco.scenario import load_scenario

__all__ = ["Environment", "load_scenario"]
__version__ = "0.1.0"
