import sys

from common.service import service_main
from services.sgen.config import Settings
from services.sgen.node import run

sys.exit(service_main("sgen", Settings, run, description="co-speech gestures from each sentence's audio"))
