"""Where the package's JSBSim files live (package data; never the jsbsim wheel's folders)."""

from pathlib import Path

AIRCRAFT_ROOT = Path(__file__).resolve().parents[1] / "aircraft"
"""JSBSim root of the project: ``f18/f18.xml``, ``engine/``, ``systems/``."""
AIRCRAFT_NAME = "f18"
AIRCRAFT_XML = AIRCRAFT_ROOT / AIRCRAFT_NAME / f"{AIRCRAFT_NAME}.xml"
SYSTEMS_DIR = AIRCRAFT_ROOT / "systems"
ENGINE_DIR = AIRCRAFT_ROOT / "engine"
ENGINES_XML = SYSTEMS_DIR / "f18-engines.xml"
CANONICAL_IC = AIRCRAFT_ROOT / AIRCRAFT_NAME / "reset00.xml"
