import pytest

import passivewalk as pw


@pytest.fixture(scope="session")
def simplest():
    return pw.Simplest(slope=0.009)


@pytest.fixture(scope="session")
def gaits(simplest):
    return {name: pw.find_gait(simplest, name) for name in ("long", "short")}
