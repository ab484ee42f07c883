"""Test-suite configuration: Hypothesis profiles.

``HYPOTHESIS_PROFILE=ci`` (set by ``.ci/run``) derandomises Hypothesis: the examples follow
from the test's source, so a CI run is reproducible and cannot fail by chance on a case no
earlier run saw. Local runs (profile ``dev``, the default) keep exploring new random examples;
failures they find are pinned with ``@example`` in the test.
"""

from __future__ import annotations

import os

from hypothesis import settings

settings.register_profile("ci", derandomize=True, print_blob=True)
settings.register_profile("dev")
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "dev"))
