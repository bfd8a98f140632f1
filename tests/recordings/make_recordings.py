"""Cut the committed test recordings out of a demo run on our own sentences.

    medgest demo --out /tmp/own --sentences tests/recordings/own_consultation.tsv --no-render
    python tests/recordings/make_recordings.py /tmp/own/recording.mcap

writes, next to this file:
- audio_3_sentences.mcap: the microphone chunks of the first three sentences (for asr)
- utterances.mcap: every asr/utterance (text, t0, t1 and audio; for gsd and sgen)
- labels_trajectories.mcap: gsd/label + mimic/ and sgen/trajectory (for motion)
"""

from __future__ import annotations

import sys
from pathlib import Path

from common.codec import decode
from common.messages import AudioChunk, Utterance
from common.recording import McapRecorder, read

HERE = Path(__file__).parent


def main(src: str) -> None:
    msgs = list(read(src))
    utts = [m for m in msgs if m.key.endswith("/asr/utterance")]
    third_end = decode(utts[2].payload, Utterance).t1 + 1.2  # audio clock: chunk t0 vs utterance t1
    with McapRecorder(HERE / "audio_3_sentences.mcap") as rec:
        for m in msgs:
            if m.key.endswith("/audio/chunk") and decode(m.payload, AudioChunk).t0 <= third_end:
                rec.add(m.key, m.payload, m.t_ns)
    with McapRecorder(HERE / "utterances.mcap") as rec:
        for m in utts:
            rec.add(m.key, m.payload, m.t_ns)
    keep = ("/gsd/label", "/mimic/trajectory", "/sgen/trajectory")
    with McapRecorder(HERE / "labels_trajectories.mcap") as rec:
        for m in msgs:
            if m.key.endswith(keep):
                rec.add(m.key, m.payload, m.t_ns)


if __name__ == "__main__":
    main(sys.argv[1])
