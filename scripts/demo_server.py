"""Runs scripts/demo.py against the pvserver that Testing/harness/clientserver.sh started."""
import os
import runpy
import sys

sys.argv = [os.path.join(os.path.dirname(__file__), "demo.py"), sys.argv[1], sys.argv[2],
            "--server", os.environ["BE_SERVER_PORT"]]
runpy.run_path(sys.argv[0], run_name="__main__")
