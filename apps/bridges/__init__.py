"""Sensor bridges: the robot's and the site's microphones and cameras onto the bus.

Each is one process, ``medgest bridge ACTION``, publishing for one robot (``--robot``):

- ``audio`` (audio.py): a sound or video file, or a sounddevice microphone, as
  AudioChunk (int16 mono 16 kHz) on ``keys.AUDIO`` (medgest/<robot>/audio/chunk),
  ``source`` "file" / "mic". Clock: a file's t0 is ``--start-at`` (default now) plus
  the sample offset, sent when its last sample would have been captured; the
  microphone's t0 is this host's time of capture.
- ``camera`` (camera.py): a video file or a camera device as CameraFrame (RGB) on
  ``keys.CAMERA`` (camera/frame). Clock: frame i of a file gets t = ``--start-at`` +
  i / fps and is sent then, so an audio and a camera bridge started with the same
  ``--start-at`` share one clock; a device frame gets this host's time of capture.
- ``naoqi`` (naoqi.py): Pepper's front microphone (ALAudioDevice) and top camera
  (ALVideoDevice) as AudioChunk and CameraFrame on the same two keys. Clock: the
  robot's own timestamps, so its audio and video agree. Settings: ``[bridge]``.

Each announces itself on the bus under its service name: ``asr-bridge`` (audio),
``camera``, ``bridge`` (naoqi). The two that send audio pass it through
common.outbox (held across an ASR restart) and publish a ServiceState with its
counters and, for naoqi, frames, chunks, rejects and faults.
"""
