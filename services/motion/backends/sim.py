"""PyBullet backend: the project's own Pepper (services/motion/model.py), headless
DIRECT mode, position control; each ``send`` sets the targets and steps the
simulation by one control period (1/50 s at 240 Hz physics)."""

from __future__ import annotations

import logging
from typing import Any

import numpy as np
import pybullet as p

from common.joints import JOINT_NAMES, LOWER, N_JOINTS, REST_POSE, UPPER
from services.motion.backends.base import Backend, BackendError
from services.motion.model import URDF_PATH

log = logging.getLogger(__name__)


def load_robot(client: int) -> tuple[int, list[int]]:
    """Load the model into a pybullet client; (body id, joint indices in JOINT_NAMES order)."""
    body = p.loadURDF(str(URDF_PATH), useFixedBase=True, physicsClientId=client)
    by_name = {
        p.getJointInfo(body, i, physicsClientId=client)[1].decode(): i
        for i in range(p.getNumJoints(body, physicsClientId=client))
    }
    return body, [by_name[n] for n in JOINT_NAMES]


class PyBulletBackend(Backend):
    name = "pybullet"
    supports_stiffness = True

    def __init__(self, control_dt: float = 0.02, physics_hz: int = 240, gravity: bool = True):
        self.control_dt = control_dt
        self.physics_dt = 1.0 / physics_hz
        self.substeps = max(1, round(control_dt / self.physics_dt))
        self.gravity = gravity
        self._client: int | None = None
        self._body = -1
        self._joints: list[int] = []
        self._stiff = True

    @classmethod
    def from_settings(cls, settings: Any) -> PyBulletBackend:
        return cls(control_dt=1.0 / settings.control_hz)

    def connect(self) -> None:
        if self._client is not None:
            return
        self._client = p.connect(p.DIRECT)
        if self._client < 0:
            self._client = None
            raise BackendError("pybullet DIRECT connection failed")
        c = self._client
        p.setTimeStep(self.physics_dt, physicsClientId=c)
        p.setGravity(0, 0, -9.81 if self.gravity else 0.0, physicsClientId=c)
        self._body, self._joints = load_robot(c)
        self.reset(REST_POSE)
        log.info("pybullet Pepper loaded (%d joints)", len(self._joints))

    @property
    def is_connected(self) -> bool:
        return self._client is not None and p.isConnected(physicsClientId=self._client)

    def _need(self) -> int:
        if not self.is_connected:
            raise BackendError("pybullet backend is not connected")
        assert self._client is not None
        return self._client

    def reset(self, positions: np.ndarray) -> None:
        """Put the joints at ``positions`` (no dynamics): the starting pose."""
        c = self._need()
        for j, q in zip(self._joints, np.clip(positions, LOWER, UPPER)):
            p.resetJointState(self._body, j, float(q), physicsClientId=c)

    def send(self, positions: np.ndarray) -> np.ndarray:
        c = self._need()
        q = np.clip(np.asarray(positions, dtype=float).reshape(N_JOINTS), LOWER, UPPER)
        if not self._stiff:
            self.set_stiffness(True)
        p.setJointMotorControlArray(
            self._body,
            self._joints,
            p.POSITION_CONTROL,
            targetPositions=q.tolist(),
            forces=[40.0] * N_JOINTS,
            positionGains=[0.3] * N_JOINTS,
            physicsClientId=c,
        )
        for _ in range(self.substeps):
            p.stepSimulation(physicsClientId=c)
        return q

    def set_stiffness(self, on: bool) -> None:
        c = self._need()
        self._stiff = on
        if not on:  # limp: motors off, gravity lets the arms hang
            p.setJointMotorControlArray(
                self._body,
                self._joints,
                p.VELOCITY_CONTROL,
                targetVelocities=[0.0] * N_JOINTS,
                forces=[0.0] * N_JOINTS,
                physicsClientId=c,
            )

    def read(self) -> np.ndarray:
        c = self._need()
        states = p.getJointStates(self._body, self._joints, physicsClientId=c)
        return np.array([s[0] for s in states])

    def read_velocity(self) -> np.ndarray:
        c = self._need()
        return np.array([s[1] for s in p.getJointStates(self._body, self._joints, physicsClientId=c)])

    def disconnect(self) -> None:
        if self._client is not None:
            try:
                p.disconnect(physicsClientId=self._client)
            except p.error:  # already gone
                pass
            self._client = None


__all__ = ["PyBulletBackend", "load_robot"]
