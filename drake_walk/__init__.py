"""drake-walk: humanoid walking and dancing with the CoM Jacobian with embedded motion.

Choi, Kim and You, "On the Walking Control for Humanoid Robot based on the Kinematic
Resolution of CoM Jacobian with Embedded Motion", built on Drake's systems framework.
"""

__version__ = "0.1.0"
