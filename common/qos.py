"""Quality of service per stream, in one place (style.md #8).

Sensor streams keep only the latest sample (camera frames may drop under load);
audio, sentences, labels, trajectories and outcomes are reliable and block
rather than drop; operator commands are reliable and top priority.

Streams with ``history > 0`` are *recoverable*: the bus publishes them with a Zenoh
AdvancedPublisher that keeps the last ``history`` samples, sends a heartbeat with
its last sequence number every ``heartbeat_s`` (always, not only after a new sample:
a heartbeat lost with the sample it follows would hide that loss for good), and
announces itself; subscribers use an AdvancedSubscriber
that asks for that history when it (re)starts or sees a publisher appear, detects
gaps from the sequence numbers and fetches what it missed. So a restarted service,
or one whose link dropped past the session lease, catches up on what it missed
(at least once: a consumer that restarts may see a sample it already handled, and
must ignore an utterance id it has seen); a gap that cannot be filled is counted
as ``missed.<stream>``. How far back a restarted subscriber reaches is set per
stream: two minutes of sentences (a classifier that was down labels them all), but
only 20 s of labels and trajectories (a restarted arbiter must not replay a minute
of gestures). The subscriber checks that age itself (common.bus, ``expired.<stream>``):
zenoh-ext hands over its whole cache when every sample in it is older. Motion commands
keep no history at all: a restarted arbiter must never act on an old ``activate``.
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
    #: samples the publisher keeps for late joiners and recovery (0: plain pub/sub)
    history: int = 0
    #: oldest sample (seconds) a (re)starting subscriber asks for; None: any age
    max_age_s: float | None = None
    #: period of the publisher's heartbeat that lets subscribers see a lost last sample
    heartbeat_s: float = 0.5

    @property
    def recoverable(self) -> bool:
        return self.history > 0


_RELIABLE = QoS(zenoh.CongestionControl.BLOCK, zenoh.Priority.DATA)
#: sentences and outcomes: a restarted classifier or generator catches up on 2 minutes
_CATCH_UP = QoS(zenoh.CongestionControl.BLOCK, zenoh.Priority.DATA, history=64, max_age_s=120.0)
#: what the arbiter turns into motion: a restarted arbiter is offered only the last
#: 20 s (an older gesture is no use, and must not replay a minute of them)
_FRESH = QoS(zenoh.CongestionControl.BLOCK, zenoh.Priority.DATA, history=16, max_age_s=20.0)

QOS: dict[str, QoS] = {
    keys.CAMERA: QoS(zenoh.CongestionControl.DROP, zenoh.Priority.DATA_LOW, queue=2),
    keys.AUDIO: QoS(zenoh.CongestionControl.BLOCK, zenoh.Priority.DATA_HIGH, queue=1024),
    keys.UTTERANCE: _CATCH_UP,
    keys.LABEL: _FRESH,
    keys.MIMIC_TRAJECTORY: _FRESH,
    keys.SGEN_TRAJECTORY: _FRESH,
    keys.MOTION_COMMAND: QoS(zenoh.CongestionControl.BLOCK, zenoh.Priority.REAL_TIME, express=True),
    keys.MOTION_STATE: QoS(zenoh.CongestionControl.DROP, zenoh.Priority.DATA_LOW, queue=8),
    keys.MOTION_SENT: QoS(zenoh.CongestionControl.BLOCK, zenoh.Priority.DATA_LOW),
    keys.MOTION_OUTCOME: _CATCH_UP,
}


def qos_for(stream: str) -> QoS:
    return QOS.get(stream, _RELIABLE)
