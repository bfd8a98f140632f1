import sys

from common.service import service_main
from services.motion.config import Settings
from services.motion.node import run

sys.exit(service_main("motion", Settings, run, description="the medgest motion arbiter"))
