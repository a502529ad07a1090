# SPDX-License-Identifier: Apache-2.0
"""Runs the librib Python tests under CTest: exit 77 (skipped) when pytest or numpy is not
installed, otherwise pytest's own exit status. Under CI (CI=true) a missing module fails, as a
missing shared corpus does: CI installs both, so a skip there would hide a broken set-up."""
import os
import sys

try:
    import numpy  # noqa: F401
    import pytest
except ImportError as e:
    print("SKIPPED: %s (install python3-pytest and python3-numpy)" % e)
    sys.exit(1 if os.environ.get("CI") == "true" else 77)

sys.exit(pytest.main([sys.argv[1], "-q", "-p", "no:cacheprovider"]))
