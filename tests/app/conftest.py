import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import subdiv_fc_setup  # noqa: E402

subdiv_fc_setup.start()
