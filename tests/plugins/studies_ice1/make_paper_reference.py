"""Regenerate ``data/paper_set_reference.json`` (short-run reference of the calibrated set).

Run only after an intended change of the model or the calibration:
``python tests/plugins/studies_ice1/make_paper_reference.py``.
"""

import json
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from test_wear_mechanisms import PAPER_REFERENCE, PAPER_SCENARIO, paper_short_summary  # noqa: E402

if __name__ == "__main__":
    with tempfile.TemporaryDirectory() as tmp:
        out = {PAPER_SCENARIO: paper_short_summary(Path(tmp))}
    PAPER_REFERENCE.write_text(json.dumps(out, indent=1))
    print(out[PAPER_SCENARIO]["wheel_right"]["mean_radius_loss_m"])
