import sys
from pathlib import Path

# tests import their helpers (rosgraph.py) by module name
sys.path.insert(0, str(Path(__file__).resolve().parent))
