"""A robot's client for kenning's REST API (docs/api.md), standard library only.

    from kenning_client import Client
    k = Client("http://127.0.0.1:8080", token="kn_...", robot="r1")
    a = k.assess(image=open("frame.jpg", "rb").read(), session="drive-1")
    if a["action"] == "ask_human":
        prompt = k.wait_for_answer(a["prompt"]["id"], timeout=60)

Every call retries what the server says to retry: 429 and 503 after the
Retry-After it sends (else an exponential backoff), and connection failures,
up to `retries` times; any other error raises KenningError with the
problem's type, status, detail and field.
"""

import base64
import json
import random
import socket
import time
import urllib.error
import urllib.parse
import urllib.request

__all__ = ["Client", "KenningError"]


class KenningError(Exception):
    """An answer kenning refused (problem+json), or retries that ran out."""

    def __init__(self, status, problem_type, detail, field=None):
        super().__init__("%s (%s): %s%s" % (problem_type, status, detail,
                                            " [field: %s]" % field if field else ""))
        self.status, self.type, self.detail, self.field = status, problem_type, detail, field


class Client:
    """One robot's connection settings; safe to share between threads (no state
    beyond the settings)."""

    RETRY_STATUSES = (429, 503)

    def __init__(self, base_url, token, robot=None, skill=None, timeout=10.0, retries=5,
                 backoff=0.2, max_backoff=10.0):
        self.base_url = base_url.rstrip("/")
        self.token, self.robot, self.skill = token, robot, skill
        self.timeout, self.retries = timeout, retries
        self.backoff, self.max_backoff = backoff, max_backoff

    # ---- the API ------------------------------------------------------------------------------

    def assess(self, embedding=None, image=None, robot=None, skill=None, session=None,
               context=None, wait_for_audit=False):
        """Assesses one frame: `embedding` (a sequence of floats) or `image` (JPEG/PNG bytes).
        Returns the assessment (docs/api.md "Assess"): its "action" is continue, ask_human or
        request_assistance."""
        body = self._frame_body(embedding, image)
        body.update(self._who(robot, skill, session))
        if context is not None:
            body["context"] = context
        return self._call("POST", "/v1/assess" + ("?audit=written" if wait_for_audit else ""),
                          body)

    def assess_batch(self, frames, robot=None, skill=None, session=None):
        """Assesses frames in order; each a dict with "embedding" or "image" (bytes).
        Returns the list of assessments."""
        body = self._who(robot, skill, session)
        body["frames"] = [self._frame_body(f.get("embedding"), f.get("image")) for f in frames]
        return self._call("POST", "/v1/assess/batch", body)["assessments"]

    def prompt(self, prompt_id):
        return self._call("GET", "/v1/prompts/%d" % int(prompt_id))

    def wait_for_answer(self, prompt_id, timeout=60.0, poll=30):
        """Waits until a human answered the prompt, with long-polls of at most `poll` s
        (the server's limit is 60). Returns the prompt; its "status" is "answered" unless
        `timeout` passed first or the prompt timed out (then still "pending"; "timed_out" says
        the skill's prompt timeout passed and its robot is told "fallback")."""
        deadline = time.monotonic() + timeout
        while True:
            left = deadline - time.monotonic()
            wait = max(0, min(poll, round(left)))
            p = self._call("GET", "/v1/prompts/%d?wait=%d" % (int(prompt_id), wait),
                           read_timeout=wait + self.timeout)
            if (p.get("status") != "pending" or p.get("timed_out") or
                    time.monotonic() >= deadline or wait == 0):
                return p

    # ---- plumbing -----------------------------------------------------------------------------

    def _who(self, robot, skill, session):
        body = {"robot": robot or self.robot}
        if not body["robot"]:
            raise ValueError("name the robot (Client(robot=...) or robot=...)")
        if skill or self.skill:
            body["skill"] = skill or self.skill
        if session:
            body["session"] = session
        return body

    @staticmethod
    def _frame_body(embedding, image):
        if (embedding is None) == (image is None):
            raise ValueError("give a frame's embedding or its image, one of them")
        if image is not None:
            return {"image": base64.b64encode(image).decode("ascii")}
        return {"embedding": [float(x) for x in embedding]}

    def _delay(self, attempt, retry_after):
        if retry_after is not None:
            try:
                return max(0.0, float(retry_after))
            except ValueError:
                pass
        base = min(self.max_backoff, self.backoff * (2 ** attempt))
        return base * (0.5 + random.random() / 2)  # jitter: a fleet does not retry in step

    def _call(self, method, path, body=None, read_timeout=None):
        data = None if body is None else json.dumps(body).encode("utf-8")
        headers = {"Authorization": "Bearer " + self.token, "Accept": "application/json"}
        if data is not None:
            headers["Content-Type"] = "application/json"
        last = None
        for attempt in range(self.retries + 1):
            request = urllib.request.Request(self.base_url + path, data=data, method=method,
                                             headers=headers)
            retry_after = None
            try:
                with urllib.request.urlopen(request,
                                            timeout=read_timeout or self.timeout) as response:
                    return json.loads(response.read().decode("utf-8"))
            except urllib.error.HTTPError as e:
                problem = _problem(e)
                last = KenningError(e.code, problem.get("type", "/problems/unknown"),
                                    problem.get("detail", e.reason), problem.get("field"))
                if e.code not in self.RETRY_STATUSES:
                    raise last from None
                retry_after = e.headers.get("Retry-After")
            except (urllib.error.URLError, ConnectionError, socket.timeout) as e:
                last = KenningError(0, "/problems/unreachable",
                                    "%s %s: %s" % (method, self.base_url + path, e))
            if attempt < self.retries:
                time.sleep(self._delay(attempt, retry_after))
        raise last


def _problem(error):
    try:
        return json.loads(error.read().decode("utf-8"))
    except (ValueError, OSError):
        return {}
