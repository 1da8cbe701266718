"""Unit test of the Python module `hector` without services (ctest unit.python.Module).

A Client joins a namespace of its own on the test domain (HECTOR_TEST_DOMAIN, set per test by
tests/python/CMakeLists.txt); no orchestrator runs there. Checks: the module's API; an invalid
document is refused before any DDS traffic with its file:line:column, field and rule; a missing
file and a malformed job id are named; status(), jobs() and wait() with nobody to answer raise
hector.JobError with its code and a message naming what did not answer.
"""
import os
import pathlib
import random
import time
import unittest

import hector

DOMAIN = int(os.environ["HECTOR_TEST_DOMAIN"])
SOURCE = pathlib.Path(os.environ["HECTOR_SOURCE_DIR"])
NAMESPACE = f"t-pymodule-{os.getpid()}-{random.randrange(1000000)}"


class ModuleTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.client = hector.Client(domain_id=DOMAIN, namespace=NAMESPACE)

    def test_api(self):
        self.assertTrue(issubclass(hector.JobError, Exception))
        self.assertTrue(issubclass(hector.DocumentError, ValueError))
        for name in ("submit", "jobs", "job"):
            self.assertTrue(callable(getattr(hector.Client, name)), name)
        for name in ("status", "progress", "wait", "cancel", "result", "point_result"):
            self.assertTrue(callable(getattr(hector.Job, name)), name)
        self.assertEqual(repr(self.client), f"<hector.Client domain_id={DOMAIN} namespace='{NAMESPACE}'>")

    def test_invalid_document_file_names_file_line_and_rule(self):
        path = SOURCE / "tests/data/bad_missions/several_errors.textproto"
        t0 = time.monotonic()
        with self.assertRaises(hector.DocumentError) as cm:
            self.client.submit(str(path))
        elapsed = time.monotonic() - t0
        message = str(cm.exception)
        self.assertIn(f"{path}:15:32: tasks[2].hover.duration_s: value -5 violates: duration_s > 0", message)
        self.assertIn(f"{path}:16:22: tasks[3].cruise.to: violates: a cruise leg needs its destination "
                      "waypoint `to`", message)
        # Refused before any DDS traffic: a submit waits up to 10 s for an orchestrator first.
        self.assertLess(elapsed, 3.0)

    def test_invalid_document_text_is_named_text(self):
        text = (SOURCE / "tests/data/bad_missions/negative_duration.textproto").read_text()
        # As text, the relative aircraft path is relative to the current directory.
        before = os.getcwd()
        os.chdir(SOURCE / "tests/data/bad_missions")
        try:
            with self.assertRaises(hector.DocumentError) as cm:
                self.client.submit(text)
        finally:
            os.chdir(before)
        self.assertIn("<text>:12:32: tasks[2].hover.duration_s: value -10 violates: duration_s > 0",
                      str(cm.exception))

    def test_missing_file(self):
        with self.assertRaises(hector.DocumentError) as cm:
            self.client.submit("no/such/mission.textproto")
        self.assertIn("no/such/mission.textproto: no such file", str(cm.exception))

    def test_malformed_job_id(self):
        with self.assertRaises(hector.JobError) as cm:
            self.client.job("no-slash")
        self.assertEqual(cm.exception.code, "kBadRequest")
        self.assertIn("job id 'no-slash' violates", str(cm.exception))

    def test_status_without_orchestrator(self):
        job = self.client.job("nonexistent/1")
        self.assertEqual(job.id, "nonexistent/1")
        with self.assertRaises(hector.JobError) as cm:
            job.status()
        self.assertEqual(cm.exception.code, "kUnavailable")
        self.assertIn("orchestrator nonexistent did not answer", str(cm.exception))
        self.assertIn("nonexistent is not live", str(cm.exception))

    def test_jobs_without_orchestrator(self):
        with self.assertRaises(hector.JobError) as cm:
            self.client.jobs()
        self.assertEqual(cm.exception.code, "kUnavailable")
        self.assertIn(f"no hector-orchestrator answered in namespace '{NAMESPACE}'", str(cm.exception))

    def test_wait_argument_checked(self):
        with self.assertRaises(ValueError):
            self.client.job("nonexistent/2").wait(timeout=-1)

    def test_bad_domain(self):
        with self.assertRaises(RuntimeError) as cm:
            hector.Client(domain_id=500, namespace=NAMESPACE)
        self.assertIn("500", str(cm.exception))


if __name__ == "__main__":
    unittest.main(verbosity=2)
