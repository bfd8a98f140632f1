import sys

from common.service import service_main
from services.gsd.config import Settings
from services.gsd.node import run

sys.exit(service_main("gsd", Settings, run, description="gesture sentence detection"))
