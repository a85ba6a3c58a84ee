#!/usr/bin/env python3
"""Run the bt-vla CLI from a checkout: ``python cli.py run ...`` is the same program as ``bt-vla run ...``."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bt_vla.cli import main

if __name__ == "__main__":
    sys.exit(main())
