"""The one headless Chromium the browser tests share (pages.py starts it)."""

import pytest

pytest.importorskip("selenium")
import pages  # noqa: E402


@pytest.fixture(scope="session")
def driver():
    d = pages.browser()
    yield d
    d.quit()
