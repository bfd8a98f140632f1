import sys

from common.service import service_main
from services.mimic.config import Settings
from services.mimic.node import run

sys.exit(service_main("mimic", Settings, run, description="re-enact the clinician's gesture from the camera"))
