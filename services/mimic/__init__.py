"""mimic: re-enact the clinician's gesture on Pepper from the camera (issue 5)."""
