"""The shared sea environment: constants, current, wind and waves (specification levels 0-3)."""

from seamujoco.environment.environment import Constants, Environment, ModelDeclaration, SpecLevel

__all__ = ["Constants", "Environment", "ModelDeclaration", "SpecLevel"]
