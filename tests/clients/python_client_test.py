"""clients/python/kenning_client.py against a real `kenning serve` (the built one, in a
temporary folder, with a 4-d reference set named with words of tests/data/vectors/small.glove.txt:
forest around (1, 0, 0, 0), room around (0, 0, 0, 1)).

    KENNING_BINARY_DIR=build python3 tests/clients/python_client_test.py
"""

import json
import os
import re
import subprocess
import sys
import tempfile
import threading
import time
import unittest
import urllib.request

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "clients", "python"))
from kenning_client import Client, KenningError  # noqa: E402

BUILD = os.environ.get("KENNING_BINARY_DIR", os.path.join(ROOT, "build"))
KENNING = os.path.join(BUILD, "kenning")
# The served embedder must be the one the references name (vision/gist_embedder.cc); the
# frames here are embeddings, so which embedder it is does not matter otherwise.
GIST_VERSION = "gist/v1:128px,pad32,fc4,4x8gabor,4x4grid,lab4x4w0.5"


def kenning(*args):
    return subprocess.run([KENNING] + list(args), check=True, capture_output=True,
                          text=True).stdout.strip()


class ServeFixture:
    def __init__(self, *flags):
        self.dir = tempfile.TemporaryDirectory(prefix="kenning-pyclient-")
        d = self.dir.name
        with open(os.path.join(d, "refs.csv"), "w") as f:
            f.write("1,0,0,0\n0.9,0.1,0,0\n1,0,0.1,0\n0,0,0,1\n0,0.1,0,0.9\n0,0,0.1,1\n")
        with open(os.path.join(d, "labels.txt"), "w") as f:
            f.write("forest\nforest\nforest\nroom\nroom\nroom\n")
        kenning("references", "import", os.path.join(d, "refs.csv"), "--labels",
                os.path.join(d, "labels.txt"), "-o", os.path.join(d, "refs.knref"),
                "--embedder-name", "gist", "--embedder-version", GIST_VERSION)
        data = os.path.join(d, "data")
        self.robot = kenning("token", "create", "--data", data, "--name", "r1", "--role", "robot")
        self.expert = kenning("token", "create", "--data", data, "--name", "alice",
                              "--role", "expert")
        self.admin = kenning("token", "create", "--data", data, "--name", "root",
                             "--role", "admin")
        self.log = open(os.path.join(d, "serve.log"), "w+")
        self.process = subprocess.Popen(
            [KENNING, "serve", "--listen", "127.0.0.1:0", "--data", data, "--references",
             os.path.join(d, "refs.knref"), "--vectors",
             os.path.join(ROOT, "tests", "data", "vectors", "small.glove.txt"),
             "--embedder", "gist"] + list(flags),
            stdout=subprocess.DEVNULL, stderr=self.log)
        deadline = time.monotonic() + 60
        self.url = None
        while time.monotonic() < deadline and self.url is None:
            self.log.seek(0)
            m = re.search(r"listening on (http://127\.0\.0\.1:\d+)/", self.log.read())
            if m:
                self.url = m.group(1)
            elif self.process.poll() is not None:
                break
            time.sleep(0.05)
        if self.url is None:
            self.close()
            raise RuntimeError("kenning serve did not start")

    def call(self, method, path, body, token):
        request = urllib.request.Request(
            self.url + path, data=json.dumps(body).encode(), method=method,
            headers={"Authorization": "Bearer " + token, "Content-Type": "application/json"})
        with urllib.request.urlopen(request, timeout=10) as r:
            return json.loads(r.read())

    def answer(self, prompt_id, competent):
        return self.call("POST", "/v1/prompts/%d/answer" % prompt_id, {"competent": competent},
                         self.expert)

    def close(self):
        self.process.terminate()
        self.process.wait(timeout=30)
        self.log.close()
        self.dir.cleanup()


@unittest.skipUnless(os.path.exists(KENNING), "build kenning first")
class PythonClientTest(unittest.TestCase):
    def setUp(self):
        self.serve = ServeFixture("--max-waits-per-token", "1")
        self.client = Client(self.serve.url, self.serve.robot, robot="r1", backoff=0.05)

    def tearDown(self):
        self.serve.close()

    def test_a_wait_ends_when_the_skills_prompt_timeout_passes(self):
        self.serve.call("PATCH", "/v1/skills/default/settings",
                        {"version": 1, "prompt_timeout_s": 1}, self.serve.admin)
        a = self.client.assess(embedding=[0.95, 0.05, 0.05, 0], session="drive")
        self.assertEqual(a["action"], "ask_human")
        start = time.monotonic()
        p = self.client.wait_for_answer(a["prompt"]["id"], timeout=20)
        self.assertLess(time.monotonic() - start, 10)  # the deadline, not the 20 s asked for
        self.assertEqual(p["status"], "pending")
        self.assertTrue(p["timed_out"])
        self.assertEqual(p["fallback"], "request_assistance")
        # The robot's next frame of the place is told the fallback.
        b = self.client.assess(embedding=[0.95, 0.05, 0.05, 0], session="drive")
        self.assertEqual(b["action"], "request_assistance")
        self.assertEqual(b["competence"]["source"], "timeout")

    def test_an_unknown_place_asks_and_the_answer_is_waited_for(self):
        a = self.client.assess(embedding=[0.95, 0.05, 0.05, 0], session="drive")
        self.assertEqual(a["action"], "ask_human")
        self.assertEqual(a["known"]["p"], 0.0)  # empty memory: P(known) is 0 by definition
        prompt = a["prompt"]["id"]
        # Not answered within 1 s: still pending, and it said so.
        self.assertEqual(self.client.wait_for_answer(prompt, timeout=1)["status"], "pending")
        threading.Timer(0.5, self.serve.answer, (prompt, True)).start()
        started = time.monotonic()
        answered = self.client.wait_for_answer(prompt, timeout=20)
        self.assertEqual(answered["status"], "answered")
        self.assertTrue(answered["answer"]["competent"])
        self.assertLess(time.monotonic() - started, 10)  # the long-poll returned on the answer
        again = self.client.assess(embedding=[0.95, 0.05, 0.05, 0], session="drive")
        self.assertEqual(again["action"], "continue")
        batch = self.client.assess_batch([{"embedding": [0.95, 0.05, 0.05, 0]},
                                          {"embedding": [0, 0.05, 0, 0.95]}], session="drive")
        self.assertEqual([b["action"] for b in batch], ["continue", "ask_human"])

    def test_a_refusal_names_the_problem_and_is_not_retried(self):
        with self.assertRaises(KenningError) as e:
            self.client.assess(embedding=[1, 0, 0], session="drive")  # 3 of 4 dimensions
        self.assertEqual(e.exception.status, 400)
        self.assertIn("dimension", e.exception.detail)
        with self.assertRaises(KenningError) as e:
            Client(self.serve.url, "kn_not_a_token", robot="r1").assess(embedding=[1, 0, 0, 0])
        self.assertEqual(e.exception.status, 401)

    def test_429_is_retried_after_the_servers_retry_after(self):
        # One wait per token (--max-waits-per-token 1): a second concurrent wait is 429
        # with Retry-After: 5 (server/api.cc); the client sleeps that long (its own
        # backoff would have retried after 0.05 s) and gets in: the first wait has ended.
        prompt = self.client.assess(embedding=[0, 0, 0.05, 0.95])["prompt"]["id"]
        first = threading.Thread(target=self.client.wait_for_answer, args=(prompt, 2))
        first.start()
        time.sleep(0.5)  # the first wait holds the token's only slot
        started = time.monotonic()
        second = self.client.wait_for_answer(prompt, timeout=1)
        first.join()
        self.assertEqual(second["status"], "pending")
        self.assertGreater(time.monotonic() - started, 5.0)  # Retry-After, then the 1 s wait

    def test_an_unreachable_server_fails_after_the_retries(self):
        c = Client("http://127.0.0.1:9", self.serve.robot, robot="r1", retries=2, backoff=0.01)
        with self.assertRaises(KenningError) as e:
            c.assess(embedding=[1, 0, 0, 0])
        self.assertEqual(e.exception.type, "/problems/unreachable")


if __name__ == "__main__":
    unittest.main()
