"""Shared test settings: hypothesis without per-example deadlines (the machine is shared, timings vary)."""

from hypothesis import HealthCheck, settings

settings.register_profile("fsmc", deadline=None, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile("fsmc")

import json  # noqa: E402
import os  # noqa: E402
import shutil  # noqa: E402
import tempfile  # noqa: E402

import pytest  # noqa: E402

#: rerun keeps its analytics config and pending events under the XDG config and data directories
#: (``ProjectDirs("", "", "rerun")``: ``$XDG_CONFIG_HOME/rerun/analytics.json``,
#: ``$XDG_DATA_HOME/rerun/analytics/``). The tests and every process they start use a private pair, with
#: analytics off, so that they leave the user's home directory alone.
_TEST_XDG = tempfile.mkdtemp(prefix="fsmc-lab-tests-xdg-")
for _var, _sub in (("XDG_CONFIG_HOME", "config"), ("XDG_DATA_HOME", "data")):
    os.environ[_var] = os.path.join(_TEST_XDG, _sub)
os.makedirs(os.path.join(_TEST_XDG, "config", "rerun"))
with open(os.path.join(_TEST_XDG, "config", "rerun", "analytics.json"), "w") as _handle:
    json.dump({"analytics_enabled": False, "analytics_id": "fsmc-lab-tests", "metadata": {},
               "config_file_path": os.path.join(_TEST_XDG, "config", "rerun", "analytics.json"),
               "data_dir_path": os.path.join(_TEST_XDG, "data", "rerun", "analytics")}, _handle)


def pytest_unconfigure(config):
    shutil.rmtree(_TEST_XDG, ignore_errors=True)

#: Modules whose tests run whole simulations, reproductions or CLI processes: ``slow``, so that
#: ``pytest -m "not slow"`` is the quick loop for a change to one law or one module.
SLOW_MODULES = {"test_afcf", "test_afhc", "test_cli", "test_ellipse", "test_fsmhic", "test_marques1999",
                "test_sweeps", "test_baselines", "test_recording", "test_report"}


def pytest_collection_modifyitems(config, items):
    for item in items:
        module = item.module.__name__.rsplit(".", 1)[-1] if item.module is not None else ""
        if module in SLOW_MODULES or item.get_closest_marker("slow"):
            item.add_marker(pytest.mark.slow)


class ProcessGroup:
    """The processes of a CLI process started in a session of its own (``start_new_session=True``): its
    workers included, whatever started them."""

    @staticmethod
    def pids(leader: int) -> list[str]:
        """The pids of the process group ``leader`` leads (``ps -g``)."""
        import subprocess

        return subprocess.run(["ps", "-g", str(leader), "-o", "pid="], capture_output=True, text=True).stdout.split()

    def left_after(self, leader: int, timeout: float = 5.0) -> list[str]:
        """The group's pids once it is empty, or after ``timeout`` seconds."""
        import time

        deadline = time.monotonic() + timeout
        while self.pids(leader) and time.monotonic() < deadline:
            time.sleep(0.1)
        return self.pids(leader)

    def end(self, proc) -> None:
        """SIGKILL what is left of ``proc``'s group (a test that failed leaves nothing running)."""
        import signal

        if proc.poll() is None or self.pids(proc.pid):
            os.killpg(proc.pid, signal.SIGKILL)


@pytest.fixture
def process_group() -> ProcessGroup:
    return ProcessGroup()
