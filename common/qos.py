"""Quality of service per stream, in one place (style.md #8).

Sensor streams keep only the latest sample (camera frames may drop under load);
audio, sentences, labels, trajectories and outcomes are reliable and block
rather than drop; operator commands are reliable and top priority.
"""
from __future__ import annotations

from dataclasses import dataclass

import zenoh

from common import keys


@dataclass(frozen=True)
class QoS:
    congestion: zenoh.CongestionControl
    priority: zenoh.Priority
    express: bool = False
    #: depth of the subscriber's queue; 1 means "latest only"
    queue: int = 256


_RELIABLE = QoS(zenoh.CongestionControl.BLOCK, zenoh.Priority.DATA)

QOS: dict[str, QoS] = {
    keys.CAMERA: QoS(zenoh.CongestionControl.DROP, zenoh.Priority.DATA_LOW, queue=2),
    keys.AUDIO: QoS(zenoh.CongestionControl.BLOCK, zenoh.Priority.DATA_HIGH, queue=1024),
    keys.UTTERANCE: _RELIABLE,
    keys.LABEL: _RELIABLE,
    keys.MIMIC_TRAJECTORY: _RELIABLE,
    keys.SGEN_TRAJECTORY: _RELIABLE,
    keys.MOTION_COMMAND: QoS(zenoh.CongestionControl.BLOCK, zenoh.Priority.REAL_TIME, express=True),
    keys.MOTION_STATE: QoS(zenoh.CongestionControl.DROP, zenoh.Priority.DATA_LOW, queue=8),
    keys.MOTION_SENT: QoS(zenoh.CongestionControl.BLOCK, zenoh.Priority.DATA_LOW),
    keys.MOTION_OUTCOME: _RELIABLE,
}


def qos_for(stream: str) -> QoS:
    return QOS.get(stream, _RELIABLE)
