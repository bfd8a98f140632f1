"""asr: clinician speech -> one timed sentence at a time (faster-whisper, streaming).

The contract (keys, messages, settings) is in services/asr/node.py. Usage:

    medgest asr setup-models                      # once: assemble Whisper base (tiny.en needs nothing)
    medgest asr run [--set model=base] [--set vad=energy] [transport flags]
    python -m services.asr                        # the same service
    medgest asr transcribe talk.mp4 --json out.json [--model base]

Pure modules: audio (decode, resample, vet), vad (Silero/energy + segmenter),
sentences (sentence reconstruction), stream (the streaming core), offline (files
through the same core), models (what is on disk). transcriber wraps faster-whisper;
node is the bus adapter. Audio chunks come from a bridge (``medgest bridge audio``
for a file or a microphone, ``medgest bridge naoqi`` on the robot).
"""
