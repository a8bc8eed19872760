import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))


@pytest.fixture(scope="session")
def monarch():
    import flapgym

    return flapgym.load_insect("monarch")
