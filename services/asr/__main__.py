"""``python -m services.asr``: the asr service (see services/asr/node.py)."""

import sys

from common.service import service_main
from services.asr.config import Settings
from services.asr.node import run

sys.exit(service_main("asr", Settings, run, description="speech to sentences (faster-whisper)"))
